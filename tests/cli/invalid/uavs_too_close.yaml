# Two UAVs closer than safety.uav_separation at the start.
# expect: uavs[2].position: starts 0.707106781 m from uavs[1], closer than safety.uav_separation (2 m)
# expect-line: 13
name: uavs_too_close
safety: {uav_separation: 2}
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, -5, 0]
  - position: [0, 10, 10]
    target: [50, 10, 10]
    offset: [0, 5, 0]
  - position: [0.5, 10.5, 10]
    target: [50, 20, 10]
    offset: [0, 15, 0]
graph:
  adjacency: [[0, 1, 0], [1, 0, 1], [0, 1, 0]]
# expect-count: 1
