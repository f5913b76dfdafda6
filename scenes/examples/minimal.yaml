# A minimal scenario (the example in scenes/README.md): two cameras, a generated trajectory, obstacles.
# `known`: what the user states of each camera (docs/scenarios.md): the lens's focal length read off
# its zoom ring (15 mm at 10 µm pixels: 1500 px; the simulated fovy 18° is 1515.3 px, 1.0 % more), the
# image centre as the principal point, and a tape's distance to the target (true 2247.3 and 2196.3 mm).
cameras:
  - {name: front, position_mm: [2650, -50, 800], look_at_mm: [450, -50, 200], fovy_deg: 18, resolution_px: [640, 480],
     known: {focal_mm: 15.0, pixel_pitch_um: 10.0, principal_px: centre, distance_mm: 2250}}
  - {name: side, position_mm: [2300, 900, 700], look_at_mm: [450, -50, 200], fovy_deg: 18, resolution_px: [640, 480],
     known: {focal_mm: 15.0, pixel_pitch_um: 10.0, principal_px: centre, distance_mm: 2200}}
target:
  position_mm: [512.949, -243.686, 132.3]
trajectory:
  start: {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: 55}
  approach_mm: [510, -240, 135]
obstacles:
  - {region: B, type: 2}
  - {steps: [3, 4], cameras: [side]}
