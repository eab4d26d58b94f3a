# CLI test: two linked UAVs fly 100 m past one static sphere that sits between their paths.
# Small and fast (well under a second); expected to pass --check.
name: two_uavs_sphere
algorithm: A4
time: {dt: 0.05, duration: 120, record_interval: 0.5}
stop: {when_all_arrived: true, arrival_tolerance: 2.0, arrival_speed: 1.0}
safety: {uav_separation: 2.0}
dynamics: {max_speed: 10.0}
controller:
  attractive: {switch_distance: 20.0}
  repulsive: {d_min: 1.0, d_max: 10.0, q: 0.5}
  inter_uav: {d_min: 2.0, d_max: 50.0}
  velocity_damping: 0.5
formation:
  target: [100, 0, 20]
uavs:
  - position: [0, -10, 20]
    offset: [0, -10, 0]
  - position: [0, 10, 20]
    offset: [0, 10, 0]
graph:
  adjacency: [[0, 1], [1, 0]]
obstacles:
  - {type: sphere, position: [50, 0, 20], radius: 4}
