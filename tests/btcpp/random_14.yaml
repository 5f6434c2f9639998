# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #14):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        delay:
          seconds: 0.075
          child:
            retry:
              n: 1
              child:
                repeat:
                  n: 1
                  child:
                    always_failure
    - force_success:
        while_do_else:
          - reactive_sequence:
              - fallback:
                  - fallback:
                      - always_failure
                      - always_success
                      - always_success
                  - always_success
              - force_failure:
                  wait:
                    seconds: 0.05
          - always_failure
    - force_success:
        force_failure:
          sequence:
            - delay:
                seconds: 0.275
                child:
                  if_then_else:
                    - wait:
                        seconds: 0.15
                    - wait:
                        seconds: 0.05
                    - always_failure
    - force_success:
        always_success
