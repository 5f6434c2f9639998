# Engine-only: Sequence, Fallback, Inverter, ForceSuccess/ForceFailure, a failing sequence
# restarted by a fallback. Checked against BehaviorTree.CPP by tests/btcpp.rs.
version: 1
rate_hz: 20
tree:
  sequence:
    - fallback:
        - always_failure
        - always_failure
        - wait: { seconds: 0.1 }
    - inverter:
        always_failure
    - force_success:
        always_failure
    - fallback:
        - force_failure:
            always_success
        - sequence:
            - wait: { seconds: 0.1 }
            - always_failure
        - sequence:
            - always_success
            - wait: { seconds: 0.15 }
