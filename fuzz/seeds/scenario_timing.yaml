# A seed of the scenario loader's fuzzing with every sensor-timing key (docs/scenarios.md, "Sensor
# timing"): a global shutter with an exposure, and a rolling shutter in bands; what the user states of
# each camera's timing, and a loop that looks while moving and compensates ("A loop that looks while
# moving").
name: timing
cameras:
  - name: front
    position_mm: [2650, -50, 800]
    look_at_mm: [450, -50, 200]
    fovy_deg: 18
    resolution_px: [640, 480]
    timing: {exposure_ms: 8, latency_ms: 20, encoder_latency_ms: 2, frame_rate_hz: 30, subframes: 8}
    known: {timing: {exposure_ms: 8, line_time_us: 0, latency_ms: 18}}
  - name: side
    position_mm: [2300, 900, 700]
    look_at_mm: [450, -50, 200]
    fovy_deg: 18
    resolution_px: [640, 480]
    timing: {exposure_ms: 4, line_time_us: 30, frame_rate_hz: 25, band_rows: 16}
    known: {timing: {exposure_ms: 4, line_time_us: 30, latency_ms: 0}}
target:
  position_mm: [512.949, -243.686, 132.3]
trajectory:
  steps: 5
  start: {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: 55}
  approach_mm: [510, -240, 135]
motion: {mode: continuous, tool_speed_mm_s: 150, compensate: true}
