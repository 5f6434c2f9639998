# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #20):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        retry:
          n: 1
          child:
            while_do_else:
              - timeout:
                  seconds: 0.425
                  child:
                    keep_running_until_failure:
                      while_do_else:
                        - wait:
                            seconds: 0.1
                        - wait:
                            seconds: 0.2
              - run_once:
                  always_success
              - if_then_else:
                  - force_success:
                      wait:
                        seconds: 0.05
                  - wait:
                      seconds: 0.05
                  - if_then_else:
                      - always_success
                      - always_success
                      - wait:
                          seconds: 0.05
    - force_success:
        force_success:
          always_failure
