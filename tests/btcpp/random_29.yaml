# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #29):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        wait:
          seconds: 0.05
    - force_success:
        wait:
          seconds: 0.05
