# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #7):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        timeout:
          seconds: 0.125
          child:
            keep_running_until_failure:
              timeout:
                seconds: 0.325
                child:
                  if_then_else:
                    - force_success:
                        wait:
                          seconds: 0.1
                    - wait:
                        seconds: 0.05
                    - wait:
                        seconds: 0.15
    - force_success:
        force_success:
          run_once:
            fallback:
              - force_failure:
                  always_success
