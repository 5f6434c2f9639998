version: 1
tree:
  sequence:
    - always_success
    - sequnce:
        - always_success
