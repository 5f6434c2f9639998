# Engine-only, random (tools/btcpp-check/random_trees.py 16 17, #8):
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
          - inverter:
              always_failure
          - timeout:
              seconds: 0.225
              child:
                keep_running_until_failure:
                  sequence:
                    - reactive_fallback:
                        - always_success
                        - wait:
                            seconds: 0.2
          - delay:
              seconds: 0.125
              child:
                delay:
                  seconds: 0.075
                  child:
                    force_success:
                      wait:
                        seconds: 0.05
    - force_success:
        reactive_fallback:
          - always_failure
          - retry:
              n: 3
              child:
                wait:
                  seconds: 0.05
    - force_success:
        reactive_sequence:
          - force_failure:
              inverter:
                always_failure
          - always_failure
