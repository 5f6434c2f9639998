version: 1
include:
  - no_such_file.yaml
tree:
  always_success
