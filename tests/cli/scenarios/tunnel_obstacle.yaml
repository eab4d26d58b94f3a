# CLI test (issue 13, item 2): A1 at 10 m/s with dt = 1 s carries UAV 1 from x = 100 to x = 110
# in one step, straight through a 1 m sphere at x = 105 (the repulsion acts only within 0.5 m of
# the surface, which no sample comes near). Both samples are 4 m clear of the surface: only the
# swept-segment check sees the crossing. UAV 2 flies 20 m to the side and is never near.
name: tunnel_obstacle
algorithm: A1
time: {dt: 1.0, duration: 30, record_interval: 1}
stop: {when_all_arrived: true, arrival_tolerance: 1.0, arrival_speed: 100.0}
safety: {uav_separation: 2.0}
dynamics: {max_speed: 10.0}
controller:
  classic: {attractive_gain: 1.0, repulsive_gain: 1.0, influence_distance: 0.5}
formation:
  target: [200, 0, 20]
uavs:
  - position: [0, 0, 20]
    velocity: [10, 0, 0]
    offset: [0, 0, 0]
  - position: [0, 20, 20]
    velocity: [10, 0, 0]
    offset: [0, 20, 0]
graph:
  adjacency: [[0, 1], [1, 0]]
obstacles:
  - {type: sphere, position: [105, 0, 20], radius: 1}
