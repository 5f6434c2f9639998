version: 1
tree:
  subtree: a
subtrees:
  a:
    sequence:
      - subtree: b
  b:
    fallback:
      - always_failure
      - subtree: a
