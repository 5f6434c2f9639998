version: 1
tree:
  sequence:
    - wait: {seconds: 1.0}
    - wait: [1.0]
    - delay:
        seconds: -1.0
        child: always_success
    - inverter
