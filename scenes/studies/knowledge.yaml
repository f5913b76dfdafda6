# What the user states of the cameras (docs/scenarios.md, "What the user knows"): the placement error
# (9) of `flattened`, the one method that reads the statements, against the error of each, region B
# type 3 with its refinement looks visible and hidden. Each value of `known` is every camera's whole
# block, so one statement is off at a time:
# - focal: the focal length 20 % and 10 % short, right (15.153 mm at 10 µm: the simulated lens's
#   240 / tan(9°) = 1515.3 px) and 10 % and 20 % long, no distance (Z_t = f over the fitted scale);
# - distance: one distance for every camera (one tape reading for the cell), the cameras' mean 2186 mm
#   (camera to target: 2225.5, 2367.9, 1964.3 mm) 20 % and 10 % short, at it, 10 % and 20 % long; it
#   takes the place of the focal length (docs/methods.md), so each camera is also off by the spread;
# - principal: the principal point 20 px off the image's centre (the true one) on both axes, either
#   way, with the right focal length.
name: knowledge
scenario: ../paper/no_obstacle.yaml
trials: 2
set:
  method: flattened
parameters:
  - {key: obstacles, values: [[{region: B, type: 3}], [{region: B, type: 3, hides_refinement: true}]]}
  - name: known
    keys: ['cameras[0].known', 'cameras[1].known', 'cameras[2].known']
    values:
      - {focal_mm: 12.1224029, pixel_pitch_um: 10.0, principal_px: centre}
      - {focal_mm: 13.6377033, pixel_pitch_um: 10.0, principal_px: centre}
      - {focal_mm: 15.1530036, pixel_pitch_um: 10.0, principal_px: centre}
      - {focal_mm: 16.6683040, pixel_pitch_um: 10.0, principal_px: centre}
      - {focal_mm: 18.1836044, pixel_pitch_um: 10.0, principal_px: centre}
      - {distance_mm: 1748.8, principal_px: centre}
      - {distance_mm: 1967.4, principal_px: centre}
      - {distance_mm: 2186.0, principal_px: centre}
      - {distance_mm: 2404.6, principal_px: centre}
      - {distance_mm: 2623.2, principal_px: centre}
      - {focal_mm: 15.1530036, pixel_pitch_um: 10.0, principal_px: [299.5, 219.5]}
      - {focal_mm: 15.1530036, pixel_pitch_um: 10.0, principal_px: [339.5, 259.5]}
