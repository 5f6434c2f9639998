version: 1
tree:
  sequence:
    - always_success
    - subtree: pik
subtrees:
  pick:
    always_success
