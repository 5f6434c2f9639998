# Engine-only, random (tools/btcpp-check/random_trees.py 16 17, #6):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        wait:
          seconds: 0.05
    - force_success:
        fallback:
          - timeout:
              seconds: 0.275
              child:
                keep_running_until_failure:
                  force_success:
                    delay:
                      seconds: 0.125
                      child:
                        always_success
          - always_success
          - always_failure
    - force_success:
        always_failure
    - force_success:
        reactive_fallback:
          - always_failure
          - inverter:
              always_failure
          - inverter:
              run_once:
                inverter:
                  wait:
                    seconds: 0.2
