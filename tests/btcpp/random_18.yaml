# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #18):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        wait:
          seconds: 0.2
    - force_success:
        if_then_else:
          - timeout:
              seconds: 0.125
              child:
                keep_running_until_failure:
                  wait:
                    seconds: 0.1
          - reactive_sequence:
              - always_success
              - always_success
              - sequence:
                  - timeout:
                      seconds: 0.275
                      child:
                        always_success
                  - force_success:
                      wait:
                        seconds: 0.2
          - repeat:
              n: 1
              child:
                wait:
                  seconds: 0.2
