# expect: obstacles[1].radius: must be finite and > 0, got -3
# expect-line: 10
name: negative_radius
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
obstacles:
  - {type: sphere, position: [25, 20, 10], radius: 2}
  - type: sphere
    radius: -3
    position: [25, -20, 10]
# expect-count: 1
