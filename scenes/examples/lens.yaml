# The paper's cell seen through real lenses (docs/scenarios.md, "Lenses"): cam_left has calibrated
# intrinsics (non-square pixels, the principal point off the image's centre) and barrel distortion
# with small tangential terms, cam_right only a distortion; cam_centre is the paper's pinhole.
# `known` is what the user states, as in ../paper/no_obstacle.yaml (docs/scenarios.md): the same zoom
# lens read at 15 mm with 10 µm pixels (1500 px; cam_left's simulated fy is 1510 px, 0.7 % more, and
# fx 1530 px, 2.0 % more; the others' 1515.3 px, 1.0 % more), the image centre (cam_left's true
# principal point is 6.9 px right of it and 6.4 px above), and a tape's distance to the target.
name: lens
seed: 20100501

cameras:
  - name: cam_left
    position_mm: [2353.2, 837.5, 762.7]
    look_at_mm: [450, -50, 200]
    intrinsics: {fx_px: 1530.0, fy_px: 1510.0, cx_px: 326.4, cy_px: 233.1}
    distortion: {k1: -0.25, k2: 0.1, p1: 0.0005, p2: -0.0004}
    resolution_px: [640, 480]
    known: {focal_mm: 15.0, pixel_pitch_um: 10.0, principal_px: centre, distance_mm: 2250}
  - name: cam_centre
    position_mm: [2700.0, -50.0, 1018.9]
    look_at_mm: [450, -50, 200]
    fovy_deg: 18
    resolution_px: [640, 480]
    known: {focal_mm: 15.0, pixel_pitch_um: 10.0, principal_px: centre, distance_mm: 2350}
  - name: cam_right
    position_mm: [2307.9, -916.4, 561.5]
    look_at_mm: [450, -50, 200]
    fovy_deg: 18
    distortion: {k1: 0.15}
    resolution_px: [640, 480]
    known: {focal_mm: 15.0, pixel_pitch_um: 10.0, principal_px: centre, distance_mm: 1950}

target:
  position_mm: [512.949, -243.686, 132.300]
  pixels: observed

trajectory:
  steps: 21
  start: {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: 55}
  approach_mm: [512.949, -243.686, 142.3]

sensor:
  read_noise_dn: 1.0
  shot_noise_gain_dn: 0.0125
  blur_sigma_px: 0
