# Every problem is reported, not only the first.
# expect-count: 5
# expect: time.duration: expected a number, got '1 minute'
# expect-line: 13
# expect: stop.arrival_tolerance: must be finite and > 0, got 0
# expect-line: 14
# expect: controller.gains.gamma_2: unknown key (did you mean 'gamma2'?)
# expect-line: 15
# expect: uavs[0].velocity: expected a list of 3 numbers [x, y, z], got 'fast'
# expect-line: 18
# expect: obstacles[0].radius: must be finite and > 0, got nan
# expect-line: 21
time: {dt: 0.05, duration: 1 minute}
stop: {arrival_tolerance: 0}
controller: {gains: {gamma_2: 0.5}}
uavs:
  - position: [0, 0, 10]
    velocity: fast
    target: [50, 0, 10]
obstacles:
  - {type: sphere, position: [25, 20, 10], radius: .nan}
