# Engine-only, random (tools/btcpp-check/random_trees.py 16 17, #10):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        wait:
          seconds: 0.1
    - force_success:
        reactive_fallback:
          - always_success
          - force_success:
              always_failure
          - wait:
              seconds: 0.1
    - force_success:
        delay:
          seconds: 0.175
          child:
            wait:
              seconds: 0.2
