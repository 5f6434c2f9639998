version: 1
tree:
  retry:
    n: "{attempts}"
    child: always_failure
