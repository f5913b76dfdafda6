# A dataset of the paper's cell with random obstacles in front of the tool tag: 300 samples, 900
# images, 60 % of the samples with an obstacle across some camera's line of sight. Schema:
# scenes/README.md, "Dataset specs". Run: build/sm7sim dataset scenes/datasets/occlusion.yaml -o out/occlusion --jobs 2
name: occlusion
seed: 20240601
samples: 300
scene: ../paper/no_obstacle.yaml   # the three cameras and the sensor defaults

poses:
  mode: joint_limits               # drawn uniformly in these ranges, then kept if the tag is in every image
  theta1_deg: [-20, 60]
  theta2_deg: [-120, 0]
  d3_mm: [0, 150]
  tool_yaw_deg: [-25, 25]          # theta1 + theta2 + theta4: the tag faces the cameras

cameras:
  position_jitter_mm: 20           # each axis, uniform
  look_at_jitter_mm: 10
  fovy_scale: [0.95, 1.05]

lighting:
  headlight_scale: [0.7, 1.3]

sensor:
  read_noise_dn: [0.5, 2.0]
  shot_noise_gain_dn: [0.005, 0.02]
  blur_sigma_px: [0, 0.8]

obstacles:
  count: [0, 2]
  shapes: [box, sphere, cylinder]
  size_mm: [40, 120]
  distance_mm: [150, 500]
  lateral_offset: [0, 1.0]
  grey: [0.1, 0.6]
  occluded_share: 0.6
