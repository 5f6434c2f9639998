# Engine-only, random (tools/btcpp-check/random_trees.py 16 17, #13):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        force_success:
          always_success
    - force_success:
        always_failure
    - force_success:
        always_success
    - force_success:
        reactive_fallback:
          - always_failure
          - fallback:
              - always_success
              - always_failure
              - force_success:
                  always_success
          - reactive_sequence:
              - fallback:
                  - fallback:
                      - always_failure
                      - always_success
                      - always_success
                  - always_success
              - force_failure:
                  wait:
                    seconds: 0.05
