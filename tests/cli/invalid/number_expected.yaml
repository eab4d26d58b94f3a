# expect: time.dt: expected a number, got 'fast'
# expect-line: 5
name: number_expected
time:
  dt: fast
  duration: 10
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
