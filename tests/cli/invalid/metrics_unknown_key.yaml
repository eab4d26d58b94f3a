# expect: metrics.formation_tolerence: unknown key (did you mean 'formation_tolerance'?)
# expect-line: 5
name: metrics_unknown_key
metrics:
  formation_tolerence: 2
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
