# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #19):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        wait:
          seconds: 0.2
    - force_success:
        fallback:
          - timeout:
              seconds: 0.325
              child:
                always_failure
    - force_success:
        fallback:
          - if_then_else:
              - always_failure
              - always_success
              - fallback:
                  - inverter:
                      wait:
                        seconds: 0.05
                  - wait:
                      seconds: 0.05
                  - reactive_fallback:
                      - always_success
                      - always_success
                      - always_failure
                  - reactive_fallback:
                      - always_failure
