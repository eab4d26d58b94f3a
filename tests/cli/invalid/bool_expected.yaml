# Wrong type: a boolean key given a word that is not true/false.
# expect: stop.when_all_arrived: expected true or false, got 'maybe'
# expect-line: 6
name: bool_expected
stop:
  when_all_arrived: maybe
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
