# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #22):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        reactive_fallback:
          - sequence:
              - force_success:
                  always_success
              - always_success
              - sequence:
                  - always_failure
          - force_success:
              run_once:
                reactive_fallback:
                  - always_failure
                  - always_failure
    - force_success:
        always_success
