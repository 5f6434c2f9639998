# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #17):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        wait:
          seconds: 0.15
    - force_success:
        repeat:
          n: 3
          child:
            force_failure:
              run_once:
                force_success:
                  always_success
