# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #31):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        timeout:
          seconds: 0.325
          child:
            keep_running_until_failure:
              parallel:
                success: 1
                failure: 1
                children:
                  - run_once:
                      reactive_sequence:
                        - fallback:
                            - always_success
                            - always_success
                            - always_success
                        - fallback:
                            - fallback:
                                - always_failure
                            - sequence:
                                - always_failure
                        - always_failure
                  - timeout:
                      seconds: 0.325
                      child:
                        while_do_else:
                          - always_failure
                          - always_success
    - force_success:
        timeout:
          seconds: 0.375
          child:
            keep_running_until_failure:
              wait:
                seconds: 0.1
    - force_success:
        always_failure
    - force_success:
        run_once:
          always_success
