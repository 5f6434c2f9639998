version: 1
tree:
  sequence:
    - wait: {}
