# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #15):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        wait:
          seconds: 0.1
    - force_success:
        always_success
