# How fast may the arm move while the cameras look? The loop that looks while moving
# (docs/scenarios.md, "A loop that looks while moving") on the paper's scene at four speeds
# (motion.step_time_ms: the setpoint passes a step every T ms, the 21 steps take 20 T), pairing each
# frame with the encoders read with it (the paper's method) or compensating (the encoder stream
# at each sample's mid-exposure), with a global or a rolling shutter (line_time_us 0 or 20: the
# 480 rows read out over 9.6 ms) and two exposures (1 and 8 ms); every camera alike, 30 Hz, its
# frames stamped 5 ms after the trigger, the encoders sampled at the stamp; 4 sub-frames an
# exposure and rolling-shutter bands of 48 rows (cheaper than the defaults: docs/scenarios.md,
# "Sensor timing", says what they cost in accuracy). Needs the scenario keys motion and
# cameras[i].timing; a build without them refuses this spec naming the key.
name: motion
scenario: ../paper/no_obstacle.yaml
trials: 2
set:
  motion: {mode: continuous, step_time_ms: 1000, compensate: false}
  cameras[0].timing: {latency_ms: 5, exposure_ms: 1, line_time_us: 0, subframes: 4, band_rows: 48}
  cameras[1].timing: {latency_ms: 5, exposure_ms: 1, line_time_us: 0, subframes: 4, band_rows: 48}
  cameras[2].timing: {latency_ms: 5, exposure_ms: 1, line_time_us: 0, subframes: 4, band_rows: 48}
parameters:
  - {key: motion.step_time_ms, values: [1000, 400, 200, 100]}
  - {key: motion.compensate, values: [false, true]}
  - name: line_time_us
    keys: ['cameras[0].timing.line_time_us', 'cameras[1].timing.line_time_us',
           'cameras[2].timing.line_time_us']
    values: [0, 20]
  - name: exposure_ms
    keys: ['cameras[0].timing.exposure_ms', 'cameras[1].timing.exposure_ms',
           'cameras[2].timing.exposure_ms']
    values: [1, 8]
