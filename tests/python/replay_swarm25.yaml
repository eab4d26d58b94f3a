# 25 UAVs (5 x 5 grid formation in the y-z plane) for 300 s past static and moving obstacles:
# the large case of docs/replay.md (file size of tools/replay.py). Not a paper scenario; every
# value is a choice. Run: iapf_sim tests/python/replay_swarm25.yaml --out DIR
name: swarm25
algorithm: A4

time:
  dt: 0.05
  duration: 300
  record_interval: 0.5

stop:
  when_all_arrived: false     # fly the whole 300 s
  arrival_tolerance: 2.0
  arrival_speed: 1.0
  hold_time: 5.0

safety:
  uav_separation: 2.0

dynamics:
  max_speed: 10.0

controller:
  gains: {gamma1: 0.001, gamma2: 0.5, gamma3: 1.0}
  attractive:
    switch_distance: 40.0
  repulsive: {d_min: 2.0, d_max: 20.0, q: 0.5}
  inter_uav:
    d_min: 5.0
    d_max: 60.0
    attraction: deviation
    inner_region: barrier
  scales:
    length_unit: 10.0
  velocity_damping: 1.0
  unlinked: {weight: 1.0, distance: 10.0}

uavs:
  - {position: [0, 240, 40], velocity: [4, 0, 0], target: [3600, 240, 40], offset: [0, -60, -60]}
  - {position: [0, 270, 40], velocity: [4, 0, 0], target: [3600, 270, 40], offset: [0, -30, -60]}
  - {position: [0, 300, 40], velocity: [4, 0, 0], target: [3600, 300, 40], offset: [0, 0, -60]}
  - {position: [0, 330, 40], velocity: [4, 0, 0], target: [3600, 330, 40], offset: [0, 30, -60]}
  - {position: [0, 360, 40], velocity: [4, 0, 0], target: [3600, 360, 40], offset: [0, 60, -60]}
  - {position: [0, 240, 70], velocity: [4, 0, 0], target: [3600, 240, 70], offset: [0, -60, -30]}
  - {position: [0, 270, 70], velocity: [4, 0, 0], target: [3600, 270, 70], offset: [0, -30, -30]}
  - {position: [0, 300, 70], velocity: [4, 0, 0], target: [3600, 300, 70], offset: [0, 0, -30]}
  - {position: [0, 330, 70], velocity: [4, 0, 0], target: [3600, 330, 70], offset: [0, 30, -30]}
  - {position: [0, 360, 70], velocity: [4, 0, 0], target: [3600, 360, 70], offset: [0, 60, -30]}
  - {position: [0, 240, 100], velocity: [4, 0, 0], target: [3600, 240, 100], offset: [0, -60, 0]}
  - {position: [0, 270, 100], velocity: [4, 0, 0], target: [3600, 270, 100], offset: [0, -30, 0]}
  - {position: [0, 300, 100], velocity: [4, 0, 0], target: [3600, 300, 100], offset: [0, 0, 0]}
  - {position: [0, 330, 100], velocity: [4, 0, 0], target: [3600, 330, 100], offset: [0, 30, 0]}
  - {position: [0, 360, 100], velocity: [4, 0, 0], target: [3600, 360, 100], offset: [0, 60, 0]}
  - {position: [0, 240, 130], velocity: [4, 0, 0], target: [3600, 240, 130], offset: [0, -60, 30]}
  - {position: [0, 270, 130], velocity: [4, 0, 0], target: [3600, 270, 130], offset: [0, -30, 30]}
  - {position: [0, 300, 130], velocity: [4, 0, 0], target: [3600, 300, 130], offset: [0, 0, 30]}
  - {position: [0, 330, 130], velocity: [4, 0, 0], target: [3600, 330, 130], offset: [0, 30, 30]}
  - {position: [0, 360, 130], velocity: [4, 0, 0], target: [3600, 360, 130], offset: [0, 60, 30]}
  - {position: [0, 240, 160], velocity: [4, 0, 0], target: [3600, 240, 160], offset: [0, -60, 60]}
  - {position: [0, 270, 160], velocity: [4, 0, 0], target: [3600, 270, 160], offset: [0, -30, 60]}
  - {position: [0, 300, 160], velocity: [4, 0, 0], target: [3600, 300, 160], offset: [0, 0, 60]}
  - {position: [0, 330, 160], velocity: [4, 0, 0], target: [3600, 330, 160], offset: [0, 30, 60]}
  - {position: [0, 360, 160], velocity: [4, 0, 0], target: [3600, 360, 160], offset: [0, 60, 60]}

graph:
  undirected: true
  edges:                      # grid neighbours
    - [1, 2, 1.0]
    - [1, 6, 1.0]
    - [2, 3, 1.0]
    - [2, 7, 1.0]
    - [3, 4, 1.0]
    - [3, 8, 1.0]
    - [4, 5, 1.0]
    - [4, 9, 1.0]
    - [5, 10, 1.0]
    - [6, 7, 1.0]
    - [6, 11, 1.0]
    - [7, 8, 1.0]
    - [7, 12, 1.0]
    - [8, 9, 1.0]
    - [8, 13, 1.0]
    - [9, 10, 1.0]
    - [9, 14, 1.0]
    - [10, 15, 1.0]
    - [11, 12, 1.0]
    - [11, 16, 1.0]
    - [12, 13, 1.0]
    - [12, 17, 1.0]
    - [13, 14, 1.0]
    - [13, 18, 1.0]
    - [14, 15, 1.0]
    - [14, 19, 1.0]
    - [15, 20, 1.0]
    - [16, 17, 1.0]
    - [16, 21, 1.0]
    - [17, 18, 1.0]
    - [17, 22, 1.0]
    - [18, 19, 1.0]
    - [18, 23, 1.0]
    - [19, 20, 1.0]
    - [19, 24, 1.0]
    - [20, 25, 1.0]
    - [21, 22, 1.0]
    - [22, 23, 1.0]
    - [23, 24, 1.0]
    - [24, 25, 1.0]

obstacles:
  - {type: cylinder, position: [400, 250, 0], radius: 15, height: 220}
  - {type: cylinder, position: [900, 360, 0], radius: 20, height: 220}
  - {type: sphere, position: [650, 300, 100], radius: 25}
  - {type: sphere, position: [1300, 260, 140], radius: 20}
  - {type: sphere, position: [1700, 340, 60], radius: 20}
  - {type: hemisphere, position: [1150, 300, 0], radius: 60}
  - {type: hemisphere, position: [2100, 220, 0], radius: 50}
  - {type: cylinder, position: [2400, 330, 0], radius: 15, height: 220}
  - type: sphere
    position: [1500, 900, 100]     # crosses the route near t = 150 s
    radius: 20
    motion: {to: [1500, -300, 100], speed: 4.0}
  - type: sphere
    position: [2000, -300, 130]    # crosses the route near t = 200 s
    radius: 15
    motion: {to: [2000, 900, 130], speed: 3.0}
