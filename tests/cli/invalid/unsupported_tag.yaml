# A tag outside YAML's core schema was ignored, the value read as if untagged (issue 13, item
# 10): !!binary here, whose base64 text would have become the scenario's name.
# expect: unsupported tag '!!binary' (a scenario uses YAML's core schema: no tag, or !!str, !!int, !!float, !!bool, !!null, !!seq, !!map)
# expect-line: 5
name: !!binary aGVsbG8=
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
