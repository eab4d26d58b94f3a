# expect: obstacles[0].type: expected sphere, cylinder or hemisphere, got 'spere' (did you mean 'sphere'?)
# expect-line: 8
name: unknown_obstacle_type
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
obstacles:
  - {type: spere, position: [25, 20, 10], radius: 2}
# expect-count: 1
