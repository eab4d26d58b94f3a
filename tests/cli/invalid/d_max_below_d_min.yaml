# expect: controller.repulsive.d_max: must be greater than repulsive.d_min (5), got 4
# expect-line: 7
name: d_max_below_d_min
controller:
  repulsive:
    d_min: 5
    d_max: 4
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
