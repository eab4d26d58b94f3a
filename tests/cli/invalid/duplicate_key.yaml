# expect: time.dt: duplicate key (first given at line 5)
# expect-line: 7
name: duplicate_key
time:
  dt: 0.05
  duration: 10
  dt: 0.1
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
