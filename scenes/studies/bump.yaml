# A camera bumped at the middle step (10 of 0-20): cam_centre moved 0-20 mm along its own y axis
# (down in its image) and rolled 0-2 degrees about its optical axis (the camera frame of
# docs/scenarios.md: x right, y down, z forward), per estimation method. Needs the scenario key
# cameras[i].bump (docs/scenarios.md); a build without it refuses this spec naming the key.
# Results: docs/studies.md.
name: bump
scenario: ../paper/no_obstacle.yaml
trials: 2
set:
  cameras[1].bump: {at_step: 10, translate_mm: [0, 0, 0], rotate_deg: [0, 0, 0]}
parameters:
  - {key: method, values: [paper, weighted, refine, flattened, pinhole, changepoint]}
  - {key: 'cameras[1].bump.translate_mm[1]', values: [0, 5, 10, 20]}
  - {key: 'cameras[1].bump.rotate_deg[2]', values: [0, 1, 2]}
