version: 1
subtrees:
  pick:
    always_failure
