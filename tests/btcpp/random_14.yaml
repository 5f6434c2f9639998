# Engine-only, random (tools/btcpp-check/random_trees.py 16 17, #14):
# checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - force_success:
        wait:
          seconds: 0.15
    - force_success:
        sequence:
          - delay:
              seconds: 0.275
              child:
                if_then_else:
                  - retry:
                      n: 2
                      child:
                        wait:
                          seconds: 0.05
                  - delay:
                      seconds: 0.125
                      child:
                        always_success
