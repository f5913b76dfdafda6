# The paper's experiment with no obstacle: three cameras 2.0-2.5 m in front of the SM7, looking back at
# its workspace; 21 steps toward the target of Table III. Schema: scenes/README.md.
name: no_obstacle
seed: 20100501

cameras:
  # Distances from the look-at point: 2.17 m, 2.39 m, 2.08 m; azimuths +25°, 0°, -25° about the
  # direction the arm reaches in (+x); elevations 15°, 20°, 10°.
  #
  # fovy_deg, resolution_px and the poses are the simulated cameras. `known` is what the user states
  # of each (docs/scenarios.md, "What the user knows"); only methods that need it read it (flattened):
  # - focal_mm: the zoom lens set to frame the workspace and read off its ring at the 15 mm mark. The
  #   simulated lens is 240 / tan(9°) = 1515.3 px = 15.15 mm at 10 µm: the stated 1500 px is 1.0 %
  #   short (a zoom lens's scale is read to its marks).
  # - pixel_pitch_um: the XC-ES51's 1/2-type CCD has the 6.4 x 4.8 mm image of that format, which the
  #   frame grabber samples into 640 x 480 pixels: 10 µm per image pixel, square.
  # - principal_px: centre, the image's centre (the simulated cameras' principal point is there).
  # - distance_mm: a tape from the lens to the target's place, read to 5 cm; true 2225.5, 2367.9 and
  #   1964.3 mm (+1.1 %, -0.8 %, -0.7 %).
  - name: cam_left
    position_mm: [2353.2, 837.5, 762.7]
    look_at_mm: [450, -50, 200]
    fovy_deg: 18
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
    resolution_px: [640, 480]
    known: {focal_mm: 15.0, pixel_pitch_um: 10.0, principal_px: centre, distance_mm: 1950}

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
