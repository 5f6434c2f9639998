version: 1
tree:
  choose_by:
    rechoose: sometimes
    children:
      - always_success
      - always_failure
