# expect: uavs[0].position: starts inside obstacles[0]
# expect-line: 5
name: starts_inside_obstacle
uavs:
  - position: [25, 0, 10]
    target: [50, 0, 10]
obstacles:
  - {type: cylinder, position: [25, 0, 0], radius: 3, height: 30}
# expect-count: 1
