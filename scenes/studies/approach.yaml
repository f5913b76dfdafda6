# The approach point: the trajectory's last step relative to the target (512.949, -243.686, 132.3) mm,
# above it (z) and beside it (x), and the placement error (9) the final move reaches from there.
# Results: docs/studies.md.
name: approach
scenario: ../paper/no_obstacle.yaml
trials: 2
parameters:
  - {key: 'trajectory.approach_mm[0]', values: [492.949, 502.949, 512.949, 522.949, 532.949]}
  - {key: 'trajectory.approach_mm[2]', values: [132.3, 137.3, 142.3, 152.3, 172.3]}
