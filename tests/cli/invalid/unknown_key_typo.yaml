# expect: controller.repulsive.d_mn: unknown key (did you mean 'd_min'?)
# expect-line: 7
name: unknown_key_typo
controller:
  repulsive:
    d_max: 20
    d_mn: 2
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
