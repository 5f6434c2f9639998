# Engine-only, random (tools/btcpp-check/random_trees.py 16 17, #5):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        wait:
          seconds: 0.15
    - force_success:
        retry:
          n: 3
          child:
            reactive_fallback:
              - always_failure
              - wait:
                  seconds: 0.15
    - force_success:
        timeout:
          seconds: 0.225
          child:
            wait:
              seconds: 0.2
