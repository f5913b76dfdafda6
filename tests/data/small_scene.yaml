# A two-camera, five-step scene: the base of the small sweeps of tests/app/cli (status),
# tests/cluster and tests/dask.
name: small
seed: 4242
cameras:
  - {name: front, position_mm: [2650, -50, 800], look_at_mm: [450, -50, 200], fovy_deg: 18, resolution_px: [640, 480]}
  - {name: side, position_mm: [2300, 900, 700], look_at_mm: [450, -50, 200], fovy_deg: 18, resolution_px: [640, 480]}
target:
  position_mm: [512.949, -243.686, 132.3]
trajectory:
  steps: 5
  start: {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: 55}
  approach_mm: [512.949, -243.686, 142.3]
