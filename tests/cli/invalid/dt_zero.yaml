# time.dt <= 0 (zero).
# expect: time.dt: must be finite and > 0, got 0
# expect-line: 5
name: dt_zero
time: {dt: 0, duration: 10}
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
