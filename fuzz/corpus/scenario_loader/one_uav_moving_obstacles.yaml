# CLI test: one UAV (no graph needed), two static obstacles and one moving sphere. The run does
# not stop on arrival, so its length is exactly time.duration: 30 steps of 0.1 s, every step
# recorded (record_interval 0) -> 31 rows in trajectories.csv; obstacles.csv has the 2 static
# obstacles once and the moving sphere at all 31 recorded times.
name: one_uav_moving_obstacles
algorithm: iapf
time: {dt: 0.1, duration: 3.0, record_interval: 0}
stop: {when_all_arrived: false}
dynamics: {max_speed: 5.0}
uavs:
  - position: [0, 0, 10]
    velocity: [1, 0, 0]
    target: [40, 0, 10]
obstacles:
  - {type: cylinder, position: [20, 15, 0], radius: 3, height: 30}
  - {type: hemisphere, position: [20, -15, 0], radius: 4}
  - type: sphere
    position: [30, 10, 10]
    radius: 2
    motion: {to: [30, -10, 10], speed: 2.0}
