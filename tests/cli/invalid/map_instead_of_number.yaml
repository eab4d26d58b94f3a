# Wrong type: a map where a number belongs.
# expect: time.dt: expected a number, got a map
# expect-line: 6
name: map_instead_of_number
time:
  dt: {value: 0.05}
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
