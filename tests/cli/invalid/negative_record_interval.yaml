# time.record_interval < 0.
# expect: time.record_interval: must be finite and >= 0, got -1
# expect-line: 6
name: negative_record_interval
time:
  record_interval: -1
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
