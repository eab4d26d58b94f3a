# message_timeout must be > 0 or .inf.
# expect: controller.message_timeout: must be > 0 (or .inf), got 0
# expect-line: 5
name: message_timeout_zero
controller: {message_timeout: 0}
uavs:
  - position: [0, 0, 10]
    target: [50, 0, 10]
# expect-count: 1
