# expect: obstacles[0].height: required key missing (a cylinder's height in m)
# expect-line: 8
name: cylinder_without_height
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
obstacles:
  - {type: cylinder, position: [25, 20, 0], radius: 2}
# expect-count: 1
