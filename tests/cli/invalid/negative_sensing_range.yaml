# sensing.uav_range < 0.
# expect: sensing.uav_range: must be finite and >= 0 (0: controller.inter_uav.d_max)
# expect-line: 5
name: negative_sensing_range
sensing: {uav_range: -5}
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
