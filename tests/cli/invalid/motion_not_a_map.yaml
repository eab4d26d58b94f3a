# Wrong type: motion given a scalar.
# expect: obstacles[0].motion: expected a map with keys to or speed, got 'fast'
# expect-line: 9
name: motion_not_a_map
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
obstacles:
  - {type: sphere, position: [25, 20, 10], radius: 2, motion: fast}
# expect-count: 1
