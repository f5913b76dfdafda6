# The paper's experiment with no obstacle: three cameras 2.0-2.5 m in front of the SM7, looking back at
# its workspace; 21 steps toward the target of Table III. Schema: scenes/README.md.
name: no_obstacle
seed: 20100501

cameras:
  # Distances from the look-at point: 2.17 m, 2.39 m, 2.08 m; azimuths +25°, 0°, -25° about the
  # direction the arm reaches in (+x); elevations 15°, 20°, 10°.
  - name: cam_left
    position_mm: [2353.2, 837.5, 762.7]
    look_at_mm: [450, -50, 200]
    fovy_deg: 18
    resolution_px: [640, 480]
  - name: cam_centre
    position_mm: [2700.0, -50.0, 1018.9]
    look_at_mm: [450, -50, 200]
    fovy_deg: 18
    resolution_px: [640, 480]
  - name: cam_right
    position_mm: [2307.9, -916.4, 561.5]
    look_at_mm: [450, -50, 200]
    fovy_deg: 18
    resolution_px: [640, 480]

target:
  position_mm: [512.949, -243.686, 132.300]   # Table III, "real value"
  pixels: observed                            # detect the target tag before the motion starts

trajectory:
  # Generated: joint-space interpolation from start to the IK solution of approach_mm (the tool
  # yaw theta1 + theta2 + theta4 = 0 throughout, so the tag faces the cameras).
  steps: 21
  start: {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: 55}
  approach_mm: [512.949, -243.686, 142.3]   # 10 mm above the target: the placement approaches from above

sensor:
  # A Sony XC-ES51-like CCD behind a frame grabber (vision/sensor_model.hpp explains the values).
  read_noise_dn: 1.0          # Gaussian read noise, grey levels rms
  shot_noise_gain_dn: 0.0125  # grey levels per electron: ~20 000 electrons at full scale
  blur_sigma_px: 0            # no defocus
