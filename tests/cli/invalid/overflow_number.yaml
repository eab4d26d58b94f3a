# A literal that overflows a double (1e400) is not silently infinity.
# expect: obstacles[0].radius: expected a number, got '1e400' (too large for a double; write .inf for infinity)
# expect-line: 9
name: overflow_number
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
obstacles:
  - {type: sphere, position: [25, 20, 10], radius: 1e400}
# expect-count: 1
