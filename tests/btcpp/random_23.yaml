# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #23):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        timeout:
          seconds: 0.175
          child:
            while_do_else:
              - inverter:
                  inverter:
                    always_failure
              - always_success
              - wait:
                  seconds: 0.1
    - force_success:
        always_success
