version: 1
include: [cycle_b.yaml]
tree: always_success
