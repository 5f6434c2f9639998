# Engine-only, random (tools/btcpp-check/random_trees.py 16 17, #9):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        reactive_fallback:
          - fallback:
              - while_do_else:
                  - sequence:
                      - always_failure
                  - timeout:
                      seconds: 0.225
                      child:
                        always_failure
              - run_once:
                  inverter:
                    always_success
    - force_success:
        timeout:
          seconds: 0.225
          child:
            keep_running_until_failure:
              while_do_else:
                - force_success:
                    sequence:
                      - always_failure
                - timeout:
                    seconds: 0.275
                    child:
                      always_success
                - wait:
                    seconds: 0.15
    - force_success:
        repeat:
          n: 2
          child:
            fallback:
              - always_failure
    - force_success:
        retry:
          n: 3
          child:
            repeat:
              n: 3
              child:
                retry:
                  n: 3
                  child:
                    wait:
                      seconds: 0.2
