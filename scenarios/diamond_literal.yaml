# The diamond scenario (scenarios/diamond.yaml) with the model read literally: every key marked
# "deviation" in diamond.yaml (docs/model.md deviations 4, 5, 8, 9 and 10) set back to the paper's
# text, and no acceleration limit. Kept to show what the literal reading does (see docs/model.md
# and docs/reproduction.md): the UAVs never come to rest, and the run is chaotic (collisions in
# most perturbed runs at dt <= 0.025 s).
#
# §5.1 of the paper: four UAVs in a diamond fly from Table 2's start points to its targets past
# 2 cylinders, 2 hemispheres, 4 static spheres and 1 moving sphere (Table 1).
# Every value the paper gives is used as given; every value it does not give is marked "choice".
# Model settings that deviate from the paper's literal text are marked "deviation" and explained
# in docs/model.md; scenarios/diamond_literal.yaml is the same scenario read literally.
name: diamond_literal
algorithm: A4                 # the proposed IAPF + consensus, Eq. 27

time:
  dt: 0.05                    # s (choice)
  duration: 300               # s (choice)
  record_interval: 0.5        # s between CSV rows (choice)

stop:
  when_all_arrived: true
  arrival_tolerance: 2.0      # m (choice)
  arrival_speed: 1.0          # m/s (choice)
  hold_time: 5.0              # s every UAV must have stayed arrived before the run ends (choice)

safety:
  uav_separation: 2.0         # m: no two UAVs may ever be closer (a check, choice)

dynamics:
  max_speed: 10.0             # v_max of Eq. 1, m/s (choice)

controller:
  gains: {gamma1: 0.001, gamma2: 0.5, gamma3: 1.0}   # §5.1
  attractive:
    switch_distance: 40.0     # d_uij of Eq. 12/15: §5.1's expected distance, m
  repulsive:
    d_min: 2.0                # d_omin, m (choice)
    d_max: 20.0               # d_omax, m (choice)
    q: 0.5                    # §5.1
  inter_uav:
    d_min: 5.0                # d_umin, m (choice)
    d_max: 100.0              # d_umax, m (choice: beyond the 69 m diagonal 1-4)
    attraction: literal       # Eq. 22 as printed
    inner_region: zero        # Eq. 21 as printed
  scales:
    length_unit: 1.0          # m: literal
  velocity_damping: 0.0       # Eq. 27 as printed
  unlinked: {weight: 0.0, distance: 10.0}   # Eq. 21-22 as printed: a_ij = 0 pairs do not interact
  # No acceleration limit, as the paper (Eq. 27 has none): the library's default 1e6 m/s^2 is its
  # finite stand-in. Kept unbounded on purpose: this file is the printed text, and a realistic
  # 2 g (scenarios/diamond.yaml) would be one more deviation from it (docs/model.md, deviation 3).
  max_acceleration: 1.0e6     # m/s^2

uavs:                         # Table 2 and Eq. 43 (d_uij = 40 m)
  - position: [20.0, 480.0, 129.6]
    velocity: [3.5, -3.5, 0]
    target: [470.0, 30.0, 129.6]
    offset: [0, 0, 34.641016]             # (0, 0, sqrt(3)/2 d)
  - position: [5.9, 465.9, 95.0]
    velocity: [3.5, -3.5, 0]
    target: [455.9, 15.9, 95.0]
    offset: [-14.142136, -14.142136, 0]   # (-sqrt(2)/4 d, -sqrt(2)/4 d, 0)
  - position: [34.1, 494.1, 95.0]
    velocity: [3.5, -3.5, 0]
    target: [484.1, 44.1, 95.0]
    offset: [14.142136, 14.142136, 0]
  - position: [20.0, 480.0, 60.4]
    velocity: [3.5, -3.5, 0]
    target: [470.0, 30.0, 60.4]
    offset: [0, 0, -34.641016]

graph:
  undirected: true
  adjacency:                  # Eq. 42
    - [0, 2, 2, 0]
    - [2, 0, 0, 2]
    - [2, 0, 0, 2]
    - [0, 2, 2, 0]

obstacles:                    # Table 1 positions; sizes are choices
  - {type: cylinder, position: [50, 382, 0], radius: 15, height: 200}
  - {type: cylinder, position: [118, 450, 0], radius: 15, height: 200}
  - {type: hemisphere, position: [350, 50, 0], radius: 40}
  - {type: hemisphere, position: [450, 150, 0], radius: 40}
  - {type: sphere, position: [135, 365, 95], radius: 20}
  - {type: sphere, position: [220, 280, 115], radius: 20}
  - {type: sphere, position: [220, 280, 75], radius: 20}
  - {type: sphere, position: [15, 150, 52], radius: 20}
  - type: sphere              # the moving sphere of §5.1
    position: [120, 25, 95]
    radius: 15
    motion: {to: [25, 120, 95], speed: 5.0}
