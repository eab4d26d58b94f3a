# CLI test (issue 13, item 2): two UAVs fly head-on along one line at 10 m/s with dt = 1 s under
# A1 (no inter-UAV field). They start 205 m apart, so the samples see 25 m, 5 m and then 15 m
# (the other way round): never closer than the 2 m safety distance, while between the last two
# samples they pass through each other.
name: tunnel_pair
algorithm: A1
time: {dt: 1.0, duration: 30, record_interval: 1}
stop: {when_all_arrived: true, arrival_tolerance: 1.0, arrival_speed: 100.0}
safety: {uav_separation: 2.0}
dynamics: {max_speed: 10.0}
controller:
  classic: {attractive_gain: 1.0, repulsive_gain: 1.0, influence_distance: 0.5}
uavs:
  - position: [0, 0, 20]
    velocity: [10, 0, 0]
    target: [300, 0, 20]
    offset: [0, 0, 0]
  - position: [205, 0, 20]
    velocity: [-10, 0, 0]
    target: [-95, 0, 20]
    offset: [205, 0, 0]
graph:
  adjacency: [[0, 1], [1, 0]]
