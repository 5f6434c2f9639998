version: 1
tree:
  subtree: pause
  secnds: 1.0
subtrees:
  pause:
    wait: {seconds: "{seconds}"}
