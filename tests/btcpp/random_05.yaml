# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #5):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        always_failure
    - force_success:
        reactive_sequence:
          - inverter:
              sequence:
                - timeout:
                    seconds: 0.075
                    child:
                      always_success
                - always_failure
                - timeout:
                    seconds: 0.225
                    child:
                      always_failure
                - always_success
