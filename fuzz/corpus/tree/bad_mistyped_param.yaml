version: 1
tree:
  sequence:
    - wait:
        seconds: soon
