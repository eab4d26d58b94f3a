# time.dt <= 0 (negative).
# expect: time.dt: must be finite and > 0, got -0.05
# expect-line: 6
name: dt_negative
time:
  dt: -0.05
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
