# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #2):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        always_failure
    - force_success:
        always_failure
    - force_success:
        while_do_else:
          - always_failure
          - always_success
          - run_once:
              always_success
