# Engine-only, random (tools/btcpp-check/random_trees.py 32 17, #6):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        force_failure:
          reactive_sequence:
            - always_success
            - force_failure:
                force_success:
                  wait:
                    seconds: 0.2
    - force_success:
        while_do_else:
          - while_do_else:
              - parallel:
                  success: 1
                  failure: 4
                  children:
                    - reactive_fallback:
                        - force_success:
                            force_failure:
                              always_failure
                        - force_failure:
                            sequence:
                              - always_success
                        - wait:
                            seconds: 0.1
                    - timeout:
                        seconds: 0.275
                        child:
                          wait:
                            seconds: 0.2
                    - reactive_fallback:
                        - sequence:
                            - force_failure:
                                always_success
                            - force_failure:
                                always_failure
                        - wait:
                            seconds: 0.05
                    - run_once:
                        wait:
                          seconds: 0.05
              - parallel:
                  success: 1
                  failure: 1
                  children:
                    - reactive_fallback:
                        - always_failure
                        - fallback:
                            - sequence:
                                - always_failure
                            - always_success
                            - force_failure:
                                always_failure
                        - wait:
                            seconds: 0.05
                    - while_do_else:
                        - wait:
                            seconds: 0.05
                        - wait:
                            seconds: 0.2
                        - wait:
                            seconds: 0.15
                    - delay:
                        seconds: 0.125
                        child:
                          always_success
          - always_success
          - always_failure
    - force_success:
        always_failure
    - force_success:
        reactive_fallback:
          - always_failure
          - inverter:
              always_failure
          - inverter:
              run_once:
                inverter:
                  wait:
                    seconds: 0.2
