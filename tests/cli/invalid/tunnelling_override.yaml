# Tunnelling made by a command-line override: max_speed * dt >= repulsive.d_min.
# args: --set time.dt=0.5
# expect: time.dt: dynamics.max_speed * time.dt = 5 m must be below controller.repulsive.d_min (2 m), or a UAV can cross the obstacle shell in one step
name: tunnelling_override
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
