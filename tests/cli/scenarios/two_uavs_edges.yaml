# CLI test: two_uavs_sphere.yaml with its graph given as graph.edges, the sparse form, instead of
# the adjacency matrix: [i, j, a_ij] with 1-based UAV ids; undirected, so listed once. Must write
# the same bytes as two_uavs_sphere.yaml (cli.graph_edges.two_uavs).
name: two_uavs_edges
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
  undirected: true
  edges:
    - [2, 1, 1.0]   # a_21 = a_12 = 1; d_uij from the offsets (20 m)
obstacles:
  - {type: sphere, position: [50, 0, 20], radius: 4}
