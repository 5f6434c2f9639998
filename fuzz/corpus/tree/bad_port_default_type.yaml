version: 1
tree:
  subtree: waiter
  seconds: fast
subtrees:
  waiter:
    ports: { seconds: 0.1 }
    tree:
      wait: { seconds: "{seconds}" }
