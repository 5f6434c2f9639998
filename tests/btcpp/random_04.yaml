# Engine-only, random (tools/btcpp-check/random_trees.py 16 17, #4):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        always_success
    - force_success:
        always_failure
