# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #9):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        sequence:
          - wait:
              seconds: 0.2
          - wait:
              seconds: 0.15
          - fallback:
              - always_failure
              - reactive_sequence:
                  - force_success:
                      inverter:
                        always_failure
                  - force_success:
                      fallback:
                        - always_success
                        - always_failure
                        - always_failure
                  - reactive_sequence:
                      - sequence:
                          - always_failure
                          - fallback:
                              - always_failure
                              - always_success
                              - always_success
                          - force_success:
                              always_failure
                      - wait:
                          seconds: 0.1
              - while_do_else:
                  - wait:
                      seconds: 0.2
                  - while_do_else:
                      - wait:
                          seconds: 0.15
                      - wait:
                          seconds: 0.15
                  - repeat:
                      n: 2
                      child:
                        wait:
                          seconds: 0.05
              - sequence:
                  - retry:
                      n: 3
                      child:
                        always_success
          - repeat:
              n: 3
              child:
                retry:
                  n: 3
                  child:
                    wait:
                      seconds: 0.2
    - force_success:
        reactive_sequence:
          - wait:
              seconds: 0.1
    - force_success:
        sequence:
          - wait:
              seconds: 0.2
