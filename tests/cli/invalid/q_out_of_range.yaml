# Repulsive q outside (0, 1) (above).
# expect: controller.repulsive.q: must be in (0, 1), got 1.5
# expect-line: 6
name: q_out_of_range
controller:
  repulsive: {q: 1.5}
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
