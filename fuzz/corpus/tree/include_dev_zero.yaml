version: 1
include: [/dev/zero]
tree:
  always_success: {}
