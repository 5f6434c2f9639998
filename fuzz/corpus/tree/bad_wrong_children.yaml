version: 1
tree:
  if_then_else:
    - always_success
