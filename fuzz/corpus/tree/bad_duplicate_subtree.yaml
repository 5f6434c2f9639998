version: 1
include: [dup_lib.yaml]
tree:
  subtree: pick
subtrees:
  pick:
    always_success
