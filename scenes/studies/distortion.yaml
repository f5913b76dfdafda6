# Lens distortion: radial k1 of every camera from none to a strong wide-angle barrel (-0.3), per
# estimation method. Needs the scenario key cameras[i].distortion (docs/scenarios.md); a build
# without it refuses this spec naming the key. Results: docs/studies.md.
name: distortion
scenario: ../paper/no_obstacle.yaml
trials: 2
parameters:
  - {key: method, values: [paper, weighted, refine, flattened, pinhole, changepoint]}
  - name: k1
    keys: ['cameras[0].distortion.k1', 'cameras[1].distortion.k1', 'cameras[2].distortion.k1']
    values: [0, -0.05, -0.1, -0.2, -0.3]
