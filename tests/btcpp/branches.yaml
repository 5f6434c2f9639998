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
    - while_do_else:
        # An action as the condition: once it has succeeded it keeps its result while the
        # do-branch runs (BT.CPP's StatefulActionNode), it is not restarted each tick.
        - wait: { seconds: 0.1 }
        - wait: { seconds: 0.3 }
