# Engine-only: ReactiveSequence and ReactiveFallback re-ticking their conditions every tick.
version: 1
rate_hz: 20
tree:
  sequence:
    - reactive_sequence:
        - always_success
        - inverter:
            always_failure
        - wait: { seconds: 0.2 }
    - reactive_fallback:
        - always_failure
        - wait: { seconds: 0.15 }
    - inverter:
        reactive_sequence:
          - always_success
          - always_failure
          - wait: { seconds: 1.0 }
    - reactive_fallback:
        - always_failure
        - always_success
        - wait: { seconds: 1.0 }
