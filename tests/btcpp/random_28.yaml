# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #28):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        timeout:
          seconds: 0.375
          child:
            keep_running_until_failure:
              force_failure:
                wait:
                  seconds: 0.2
    - force_success:
        always_failure
    - force_success:
        timeout:
          seconds: 0.275
          child:
            timeout:
              seconds: 0.175
              child:
                always_failure
