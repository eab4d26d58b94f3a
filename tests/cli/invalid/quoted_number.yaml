# expect: dynamics.max_speed: expected a number, got the string "10" (write numbers without quotes)
# expect-line: 4
name: quoted_number
dynamics: {max_speed: "10"}
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
