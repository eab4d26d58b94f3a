# Inter-UAV d_min >= d_max (equal).
# expect: controller.inter_uav.d_max: must be greater than inter_uav.d_min (3), got 3
# expect-line: 8
name: inter_uav_d_min_equals_d_max
controller:
  inter_uav:
    d_min: 3
    d_max: 3
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
