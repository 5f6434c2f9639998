version: 1
tree:
  sequence:
    - always_success
   - always_failure
