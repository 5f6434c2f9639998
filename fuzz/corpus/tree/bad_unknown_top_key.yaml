version: 1
tre:
  always_success
