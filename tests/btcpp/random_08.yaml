# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #8):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        wait:
          seconds: 0.15
    - force_success:
        while_do_else:
          - wait:
              seconds: 0.2
          - timeout:
              seconds: 0.225
              child:
                keep_running_until_failure:
                  sequence:
                    - reactive_fallback:
                        - always_success
                        - wait:
                            seconds: 0.2
    - force_success:
        delay:
          seconds: 0.125
          child:
            delay:
              seconds: 0.075
              child:
                force_success:
                  always_success
    - force_success:
        wait:
          seconds: 0.15
