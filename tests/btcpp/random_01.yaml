# Engine-only, random (tools/btcpp-check/random_trees.py 16 17, #1):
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
          - always_success
          - parallel:
              success: 1
              failure: -1
              children:
                - timeout:
                    seconds: 0.375
                    child:
                      keep_running_until_failure:
                        reactive_fallback:
                          - fallback:
                              - always_failure
                              - force_failure:
                                  always_success
                          - force_failure:
                              inverter:
                                always_failure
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
          - fallback:
              - always_failure
              - while_do_else:
                  - always_success
                  - always_success
                  - run_once:
                      wait:
                        seconds: 0.15
              - reactive_sequence:
                  - always_failure
