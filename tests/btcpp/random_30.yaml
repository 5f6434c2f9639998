# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #30):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        timeout:
          seconds: 0.075
          child:
            run_once:
              timeout:
                seconds: 0.125
                child:
                  always_success
    - force_success:
        while_do_else:
          - wait:
              seconds: 0.2
          - wait:
              seconds: 0.2
    - force_success:
        sequence:
          - timeout:
              seconds: 0.275
              child:
                parallel:
                  success: 3
                  failure: 1
                  children:
                    - wait:
                        seconds: 0.2
                    - parallel:
                        success: 4
                        failure: 4
                        children:
                          - always_success
                          - wait:
                              seconds: 0.2
                          - always_success
                          - wait:
                              seconds: 0.15
                    - always_failure
    - force_success:
        always_success
