# How fast may the arm move while the cameras look? The loop that looks while moving
# (docs/scenarios.md, "A loop that looks while moving") on the paper's scene at seven tool speeds
# (motion.tool_speed_mm_s: the setpoint passes a step every T ms, T making the chords between the
# 21 steps' tool points take 20 T at that mean speed), pairing each frame with the encoders read
# with it (the paper's method) or compensating (the encoder stream at each sample's mid-exposure),
# with a global or a rolling shutter (line_time_us 0 or 20: the 480 rows start over 9.6 ms) and two
# exposures (2 and 16 ms); every camera alike, 30 Hz, its frames stamped 5 ms after the trigger, the
# encoders sampled at the stamp, the user stating each camera's timing as it is
# (cameras[i].known.timing, what compensation reads); 4 sub-frames an exposure and rolling-shutter
# bands of 48 rows (cheaper than the defaults: docs/scenarios.md, "Sensor timing", says what they
# cost in accuracy). Results: docs/studies.md ("Looking while moving").
name: motion
scenario: ../paper/no_obstacle.yaml
trials: 2
set:
  motion: {mode: continuous, tool_speed_mm_s: 20, compensate: false}
  cameras[0].timing: {latency_ms: 5, exposure_ms: 2, line_time_us: 0, subframes: 4, band_rows: 48}
  cameras[1].timing: {latency_ms: 5, exposure_ms: 2, line_time_us: 0, subframes: 4, band_rows: 48}
  cameras[2].timing: {latency_ms: 5, exposure_ms: 2, line_time_us: 0, subframes: 4, band_rows: 48}
  cameras[0].known.timing: {latency_ms: 5, exposure_ms: 2, line_time_us: 0}
  cameras[1].known.timing: {latency_ms: 5, exposure_ms: 2, line_time_us: 0}
  cameras[2].known.timing: {latency_ms: 5, exposure_ms: 2, line_time_us: 0}
parameters:
  - {key: motion.tool_speed_mm_s, values: [25, 50, 100, 200, 400, 600, 800]}
  - {key: motion.compensate, values: [false, true]}
  - name: line_time_us
    keys: ['cameras[0].timing.line_time_us', 'cameras[1].timing.line_time_us',
           'cameras[2].timing.line_time_us', 'cameras[0].known.timing.line_time_us',
           'cameras[1].known.timing.line_time_us', 'cameras[2].known.timing.line_time_us']
    values: [0, 20]
  - name: exposure_ms
    keys: ['cameras[0].timing.exposure_ms', 'cameras[1].timing.exposure_ms',
           'cameras[2].timing.exposure_ms', 'cameras[0].known.timing.exposure_ms',
           'cameras[1].known.timing.exposure_ms', 'cameras[2].known.timing.exposure_ms']
    values: [2, 16]
