# The paper's method on its obstacle conditions with and without a strong barrel lens: no obstacle,
# region A types 10 and 11, region B types 1-3, each with k1 = 0 and k1 = -0.3 on all three cameras
# (the extremes of distortion.yaml), 10 trials per point as `sm7sim paper` runs them. Results:
# docs/studies.md ("Lens distortion").
name: distortion_regions
scenario: ../paper/no_obstacle.yaml
trials: 10
set:
  method: paper
parameters:
  - name: k1
    keys: ['cameras[0].distortion.k1', 'cameras[1].distortion.k1', 'cameras[2].distortion.k1']
    values: [0, -0.3]
  - key: obstacles
    values:
      - []
      - [{region: A, type: 10}]
      - [{region: A, type: 11}]
      - [{region: B, type: 1}]
      - [{region: B, type: 2}]
      - [{region: B, type: 3}]
