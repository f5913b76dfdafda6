# The approach point in every direction: the trajectory's last step at offsets from the target
# (512.949, -243.686, 132.3) mm of 0-50 mm above, 10 mm below, 10 and 20 mm to each side in x and y at
# the target's height, the scenario's first approach point (495, -215, 160) mm, and (30, 30, 10) mm
# scaled to 44 mm (44 / sqrt(1900) = 1.00943); 3 trials each, no obstacle. Results: docs/results.md
# ("How the approach point sets the error level").
name: approach_directions
scenario: ../paper/no_obstacle.yaml
trials: 3
parameters:
  - key: trajectory.approach_mm
    values:
      - [512.949, -243.686, 132.3]
      - [512.949, -243.686, 137.3]
      - [512.949, -243.686, 142.3]
      - [512.949, -243.686, 152.3]
      - [512.949, -243.686, 157.3]
      - [512.949, -243.686, 182.3]
      - [512.949, -243.686, 122.3]
      - [522.949, -243.686, 132.3]
      - [502.949, -243.686, 132.3]
      - [512.949, -233.686, 132.3]
      - [512.949, -253.686, 132.3]
      - [532.949, -243.686, 132.3]
      - [492.949, -243.686, 132.3]
      - [512.949, -223.686, 132.3]
      - [512.949, -263.686, 132.3]
      - [495, -215, 160]
      - [543.232, -213.403, 142.394]
