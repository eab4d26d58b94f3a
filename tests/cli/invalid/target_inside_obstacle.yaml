# A target no UAV can arrive at (a check added to iapf::validate): inside a static obstacle, or
# deeper in its d_omin shell than stop.arrival_tolerance.
# expect-count: 2
# expect: uavs[0].target: lies inside obstacles[0] (signed distance -2 m): the UAV cannot arrive
# expect-line: 11
# expect: uavs[1].target: lies 0.8 m from obstacles[1], inside its controller.repulsive.d_min (2 m) shell by more than stop.arrival_tolerance (1 m): the UAV cannot arrive
# expect-line: 14
name: target_inside_obstacle
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
    offset: [0, -10, 0]
  - position: [0, 20, 10]
    target: [50, 20, 10]
    offset: [0, 10, 0]
graph:
  adjacency: [[0, 1], [1, 0]]
obstacles:
  - {type: sphere, position: [50, 1, 10], radius: 3}
  - {type: cylinder, position: [50, 23.8, 0], radius: 3, height: 30}
