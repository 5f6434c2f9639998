# Engine-only, random (tools/btcpp-check/random_trees.py 16 17, #11):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        delay:
          seconds: 0.225
          child:
            wait:
              seconds: 0.2
    - force_success:
        wait:
          seconds: 0.15
    - force_success:
        force_success:
          sequence:
            - force_success:
                while_do_else:
                  - always_success
                  - wait:
                      seconds: 0.05
                  - wait:
                      seconds: 0.15
            - always_success
            - sequence:
                - fallback:
                    - wait:
                        seconds: 0.15
                    - always_failure
                    - always_success
                    - wait:
                        seconds: 0.05
                - force_failure:
                    always_failure
                - reactive_fallback:
                    - always_failure
                    - always_success
                - retry:
                    n: 2
                    child:
                      wait:
                        seconds: 0.2
            - force_failure:
                timeout:
                  seconds: 0.125
                  child:
                    wait:
                      seconds: 0.2
    - force_success:
        force_failure:
          force_failure:
            retry:
              n: 1
              child:
                retry:
                  n: 1
                  child:
                    wait:
                      seconds: 0.15
