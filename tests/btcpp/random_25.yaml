# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #25):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        run_once:
          wait:
            seconds: 0.15
    - force_success:
        always_failure
