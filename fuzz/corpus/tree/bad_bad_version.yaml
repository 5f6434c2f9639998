version: 2
tree: always_success
