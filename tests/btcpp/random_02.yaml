# Engine-only, random (tools/btcpp-check/random_trees.py 16 17, #2):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        fallback:
          - parallel:
              success: 1
              failure: 3
              children:
                - timeout:
                    seconds: 0.125
                    child:
                      keep_running_until_failure:
                        inverter:
                          wait:
                            seconds: 0.15
                - force_failure:
                    always_failure
                - inverter:
                    delay:
                      seconds: 0.075
                      child:
                        always_success
          - wait:
              seconds: 0.1
    - force_success:
        sequence:
          - always_success
          - inverter:
              repeat:
                n: 1
                child:
                  while_do_else:
                    - always_failure
                    - always_success
                    - always_success
          - if_then_else:
              - reactive_fallback:
                  - sequence:
                      - always_success
                  - sequence:
                      - force_success:
                          always_success
                      - always_success
                  - wait:
                      seconds: 0.15
              - reactive_sequence:
                  - inverter:
                      always_success
              - reactive_sequence:
                  - fallback:
                      - always_failure
                  - wait:
                      seconds: 0.2
          - sequence:
              - always_success
              - force_failure:
                  reactive_sequence:
                    - always_success
                    - always_failure
              - force_success:
                  always_failure
    - force_success:
        timeout:
          seconds: 0.225
          child:
            keep_running_until_failure:
              always_success
