# expect: time.dt: dynamics.max_speed * time.dt = 5 m must be below controller.repulsive.d_min (2 m)
# expect-line: 4
name: tunnelling_time_step
time: {dt: 0.5, duration: 10}
dynamics: {max_speed: 10}
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
