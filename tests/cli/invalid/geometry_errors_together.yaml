# Initial geometry: one UAV inside an obstacle and another closer than the safety distance, both reported.
# expect-count: 2
# expect: uavs[1].position: starts inside obstacles[0] (signed distance -3 m)
# expect-line: 12
# expect: uavs[2].position: starts 0.2 m from uavs[0], closer than safety.uav_separation (1 m)
# expect-line: 15
name: geometry_errors_together
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, -5, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 5, 0]
  - position: [0.2, 0, 10]
    target: [50, 20, 10]
    offset: [0, 15, 0]
graph:
  adjacency: [[0, 1, 0], [1, 0, 1], [0, 1, 0]]
obstacles:
  - {type: sphere, position: [0, 10, 10], radius: 3}
