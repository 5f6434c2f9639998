version: 1
include: [cycle_a.yaml]
