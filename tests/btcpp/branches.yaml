# Engine-only: IfThenElse and WhileDoElse, with conditions that fail, succeed and run.
version: 1
rate_hz: 20
tree:
  sequence:
    - if_then_else:
        - always_failure
        - always_failure
        - wait: { seconds: 0.1 }
    - if_then_else:
        - wait: { seconds: 0.1 }
        - wait: { seconds: 0.1 }
    - while_do_else:
        - always_failure
        - always_failure
        - wait: { seconds: 0.1 }
    - while_do_else:
        - always_success
        - wait: { seconds: 0.2 }
        - always_failure
    - force_success:
        while_do_else:
          - always_failure
          - wait: { seconds: 0.2 }
