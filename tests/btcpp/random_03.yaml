# Engine-only, random (tools/btcpp-check/random_trees.py 16 17, #3):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        wait:
          seconds: 0.2
    - force_success:
        reactive_fallback:
          - force_success:
              force_failure:
                always_failure
          - force_failure:
              sequence:
                - always_success
          - always_success
    - force_success:
        retry:
          n: 3
          child:
            reactive_fallback:
              - sequence:
                  - force_failure:
                      always_success
                  - force_failure:
                      always_failure
              - wait:
                  seconds: 0.2
