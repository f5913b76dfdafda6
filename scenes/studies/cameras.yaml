# How many cameras, and how far: the placement error (9) of every estimation method (docs/methods.md)
# with 2-6 cameras at 1.5-4 m, arranged by the rule of docs/sweeps.md (the default scene's azimuth
# span and elevations; fovy keeps the field at the look-at point). One trial per point: the trials'
# noise moves the error by about 0.01 mm (docs/results.md). Results: docs/studies.md.
name: cameras
scenario: ../paper/no_obstacle.yaml
trials: 1
parameters:
  - {key: method, values: [paper, weighted, refine, flattened, pinhole]}
  - {key: cameras.count, values: [2, 3, 4, 5, 6]}
  - {key: cameras.distance_mm, values: [1500, 2500, 4000]}
