version: 1
tree:
  wait:
    seconds: 1.0
    seconds: 2.0
