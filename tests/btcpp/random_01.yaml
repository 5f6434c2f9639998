# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #1):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        force_failure:
          force_failure:
            always_failure
    - force_success:
        wait:
          seconds: 0.2
    - force_success:
        timeout:
          seconds: 0.175
          child:
            retry:
              n: 3
              child:
                run_once:
                  always_success
    - force_success:
        while_do_else:
          - while_do_else:
              - parallel:
                  success: 1
                  failure: -1
                  children:
                    - timeout:
                        seconds: 0.375
                        child:
                          keep_running_until_failure:
                            always_success
                    - timeout:
                        seconds: 0.275
                        child:
                          always_success
                    - fallback:
                        - wait:
                            seconds: 0.2
                        - wait:
                            seconds: 0.05
                        - always_success
              - wait:
                  seconds: 0.1
              - repeat:
                  n: 1
                  child:
                    always_success
          - reactive_fallback:
              - force_failure:
                  always_failure
              - always_failure
