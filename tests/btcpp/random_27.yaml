# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #27):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        force_success:
          force_success:
            inverter:
              retry:
                n: 1
                child:
                  wait:
                    seconds: 0.1
    - force_success:
        inverter:
          always_failure
    - force_success:
        force_failure:
          reactive_sequence:
            - force_success:
                inverter:
                  always_failure
            - inverter:
                inverter:
                  always_failure
            - repeat:
                n: 3
                child:
                  if_then_else:
                    - wait:
                        seconds: 0.15
                    - wait:
                        seconds: 0.2
                    - wait:
                        seconds: 0.05
