# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #21):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        inverter:
          fallback:
            - repeat:
                n: 3
                child:
                  timeout:
                    seconds: 0.125
                    child:
                      wait:
                        seconds: 0.2
            - fallback:
                - wait:
                    seconds: 0.2
                - always_failure
                - always_failure
                - parallel:
                    success: 1
                    failure: 1
                    children:
                      - wait:
                          seconds: 0.15
                      - always_success
                      - always_failure
                      - always_failure
            - force_failure:
                wait:
                  seconds: 0.1
    - force_success:
        always_success
    - force_success:
        always_success
