version: 1
tree:
  subtree: waiter
subtrees:
  waiter:
    ports: { seconds: 0.1, sconds: 3 }
    tree:
      wait: { seconds: "{seconds}" }
