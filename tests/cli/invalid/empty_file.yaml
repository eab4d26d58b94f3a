# A document with nothing but comments (these expectation lines) is empty: uavs is missing.
# (A true 0-byte file is checked by cli.output.empty_file, tests/cmake/output_integrity.cmake.)
# expect: uavs: required key missing (the list of UAVs, each with position and target)
# expect-line: 1
# expect-count: 1
