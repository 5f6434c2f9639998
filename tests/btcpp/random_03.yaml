# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #3):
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
          n: 2
          child:
            always_success
    - force_success:
        force_failure:
          run_once:
            parallel:
              success: -1
              failure: 2
              children:
                - if_then_else:
                    - always_success
                    - always_failure
                    - always_failure
                - wait:
                    seconds: 0.2
    - force_success:
        wait:
          seconds: 0.1
