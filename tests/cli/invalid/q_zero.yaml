# Repulsive q outside (0, 1) (the open lower bound).
# expect: controller.repulsive.q: must be in (0, 1), got 0
# expect-line: 7
name: q_zero
controller:
  repulsive:
    q: 0
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
