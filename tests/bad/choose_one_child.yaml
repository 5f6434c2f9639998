version: 1
tree:
  choose_by:
    children:
      - always_success
