# An unterminated double quote: yaml-cpp 0.7 reads it to the end of the file as one string (no syntax error), so name swallows the rest and uavs is missing. Still rejected.
# expect: uavs: required key missing (the list of UAVs, each with position and target)
# expect-line: 4
name: "unclosed_quote
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
