# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #24):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        force_failure:
          retry:
            n: 1
            child:
              fallback:
                - delay:
                    seconds: 0.175
                    child:
                      always_success
                - wait:
                    seconds: 0.2
    - force_success:
        while_do_else:
          - always_failure
          - force_failure:
              timeout:
                seconds: 0.125
                child:
                  always_failure
    - force_success:
        while_do_else:
          - force_success:
              delay:
                seconds: 0.175
                child:
                  while_do_else:
                    - wait:
                        seconds: 0.05
                    - always_success
                    - wait:
                        seconds: 0.05
          - reactive_fallback:
              - always_failure
              - timeout:
                  seconds: 0.275
                  child:
                    keep_running_until_failure:
                      parallel:
                        success: -1
                        failure: -1
                        children:
                          - wait:
                              seconds: 0.15
                          - wait:
                              seconds: 0.2
