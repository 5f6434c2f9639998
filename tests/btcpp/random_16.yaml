# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #16):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        reactive_sequence:
          - force_success:
              always_success
          - reactive_fallback:
              - always_success
              - always_failure
              - timeout:
                  seconds: 0.225
                  child:
                    retry:
                      n: 3
                      child:
                        wait:
                          seconds: 0.1
    - force_success:
        wait:
          seconds: 0.2
    - force_success:
        force_failure:
          always_failure
