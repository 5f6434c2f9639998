# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #11):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        delay:
          seconds: 0.225
          child:
            wait:
              seconds: 0.2
    - force_success:
        wait:
          seconds: 0.15
    - force_success:
        force_success:
          sequence:
            - force_success:
                while_do_else:
                  - wait:
                      seconds: 0.15
                  - wait:
                      seconds: 0.05
            - always_success
            - wait:
                seconds: 0.05
            - fallback:
                - retry:
                    n: 3
                    child:
                      always_success
                - wait:
                    seconds: 0.1
                - always_failure
                - reactive_fallback:
                    - always_failure
                    - always_success
    - force_success:
        retry:
          n: 2
          child:
            delay:
              seconds: 0.175
              child:
                timeout:
                  seconds: 0.125
                  child:
                    always_failure
