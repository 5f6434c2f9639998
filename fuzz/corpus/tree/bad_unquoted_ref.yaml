version: 1
tree:
  sequence:
    - wait: {seconds: {delay_s}}
