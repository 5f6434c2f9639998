# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #26):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        timeout:
          seconds: 0.175
          child:
            reactive_sequence:
              - force_failure:
                  sequence:
                    - wait:
                        seconds: 0.05
                    - wait:
                        seconds: 0.05
    - force_success:
        inverter:
          always_failure
    - force_success:
        inverter:
          retry:
            n: 2
            child:
              force_failure:
                always_success
