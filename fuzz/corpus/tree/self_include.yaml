version: 1
include: [fuzz.yaml]
tree:
  always_success: {}
