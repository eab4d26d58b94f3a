# YAML syntax error: tab characters used for indentation.
# expect: YAML syntax error: illegal block entry
# expect-line: 6
name: tab_indentation
uavs:
	- position: [0, 0, 10]
	  target: [50, 0, 10]
# expect-count: 1
