# expect: metrics.formation_tolerance: must be finite and > 0, got 0
# expect-line: 8
# expect: metrics.encounter_distance: must be finite and >= 0, got -5
# expect-line: 9
# expect-count: 2
name: metrics_bad_thresholds
metrics:
  formation_tolerance: 0
  encounter_distance: -5
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
