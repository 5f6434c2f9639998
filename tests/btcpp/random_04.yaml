# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #4):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        while_do_else:
          - timeout:
              seconds: 0.075
              child:
                retry:
                  n: 3
                  child:
                    always_success
          - repeat:
              n: 1
              child:
                while_do_else:
                  - delay:
                      seconds: 0.275
                      child:
                        wait:
                          seconds: 0.05
                  - while_do_else:
                      - wait:
                          seconds: 0.2
                      - always_success
                  - timeout:
                      seconds: 0.275
                      child:
                        keep_running_until_failure:
                          wait:
                            seconds: 0.15
          - wait:
              seconds: 0.2
    - force_success:
        retry:
          n: 1
          child:
            wait:
              seconds: 0.05
