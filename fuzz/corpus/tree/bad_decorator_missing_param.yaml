version: 1
tree:
  retry: always_failure
