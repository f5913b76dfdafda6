# A marker-detector dataset with domain randomization: the occlusion spec's poses, cameras, noise and
# obstacles, plus textured floors and backgrounds, a drawn tag size, a drawn key light and colour
# images. Schema: docs/datasets.md, "Appearance". Run:
# build/sm7sim dataset scenes/datasets/appearance.yaml -o out/appearance --jobs 2
name: appearance
seed: 20240602
samples: 300
scene: ../paper/no_obstacle.yaml   # the three cameras and the sensor defaults

poses:
  mode: joint_limits
  theta1_deg: [-20, 60]
  theta2_deg: [-120, 0]
  d3_mm: [0, 150]
  tool_yaw_deg: [-25, 25]

cameras:
  position_jitter_mm: 20
  look_at_jitter_mm: 10
  fovy_scale: [0.95, 1.05]

lighting:
  headlight_scale: [0.7, 1.3]

sensor:
  read_noise_dn: [0.5, 2.0]
  shot_noise_gain_dn: [0.005, 0.02]
  blur_sigma_px: [0, 0.8]

appearance:
  floor_textures: [checker, stripes, gradient, noise]   # one drawn per sample
  background_textures: [checker, stripes, gradient, noise]
  texture_period_px: [8, 64]
  tag_side_mm: [55, 100]           # the tag face's side, white border included (the model's: 75)
  key_light: {azimuth_deg: [-90, 90], elevation_deg: [25, 75], diffuse: [0.1, 0.6]}
  color: rgb

obstacles:
  count: [0, 2]
  shapes: [box, sphere, cylinder]
  size_mm: [40, 120]
  distance_mm: [150, 500]
  lateral_offset: [0, 1.0]
  grey: [0.1, 0.6]
  occluded_share: 0.6
