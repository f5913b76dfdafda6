# A minimal scenario (the example in scenes/README.md): two cameras, a generated trajectory, obstacles.
cameras:
  - {name: front, position_mm: [2650, -50, 800], look_at_mm: [450, -50, 200], fovy_deg: 18, resolution_px: [640, 480]}
  - {name: side, position_mm: [2300, 900, 700], look_at_mm: [450, -50, 200], fovy_deg: 18, resolution_px: [640, 480]}
target:
  position_mm: [512.949, -243.686, 132.3]
trajectory:
  start: {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: 55}
  approach_mm: [510, -240, 135]
obstacles:
  - {region: B, type: 2}
  - {steps: [3, 4], cameras: [side]}
