# Required obstacle key radius missing.
# expect: obstacles[0].radius: required key missing (in m)
# expect-line: 9
name: obstacle_missing_radius
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
obstacles:
  - {type: sphere, position: [25, 20, 10]}
# expect-count: 1
