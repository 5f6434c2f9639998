# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #12):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        fallback:
          - always_success
          - always_success
          - always_success
    - force_success:
        parallel:
          success: -1
          failure: 1
          children:
            - timeout:
                seconds: 0.225
                child:
                  keep_running_until_failure:
                    delay:
                      seconds: 0.225
                      child:
                        inverter:
                          always_failure
            - wait:
                seconds: 0.1
            - parallel:
                success: 4
                failure: -1
                children:
                  - force_failure:
                      retry:
                        n: 2
                        child:
                          wait:
                            seconds: 0.15
                  - force_success:
                      always_failure
                  - wait:
                      seconds: 0.05
                  - if_then_else:
                      - retry:
                          n: 1
                          child:
                            wait:
                              seconds: 0.05
                      - reactive_sequence:
                          - force_failure:
                              fallback:
                                - always_failure
                                - always_success
                          - always_success
                          - wait:
                              seconds: 0.2
                      - run_once:
                          always_failure
    - force_success:
        inverter:
          force_success:
            always_success
