# time.duration shorter than one time step.
# expect: time.duration: must be at least time.dt (0.05)
# expect-line: 5
name: duration_below_dt
time: {dt: 0.05, duration: 0.01}
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
