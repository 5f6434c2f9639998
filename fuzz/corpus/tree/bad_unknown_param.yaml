version: 1
tree:
  wait:
    secnds: 1.0
