# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #32):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        run_once:
          timeout:
            seconds: 0.175
            child:
              run_once:
                always_failure
    - force_success:
        inverter:
          timeout:
            seconds: 0.225
            child:
              keep_running_until_failure:
                timeout:
                  seconds: 0.175
                  child:
                    while_do_else:
                      - always_success
                      - wait:
                          seconds: 0.2
                      - always_success
    - force_success:
        reactive_fallback:
          - inverter:
              always_failure
          - force_failure:
              force_failure:
                always_failure
          - reactive_fallback:
              - force_failure:
                  if_then_else:
                    - wait:
                        seconds: 0.15
                    - always_success
                    - wait:
                        seconds: 0.05
