# Engine-only: Parallel's success and failure thresholds, and the halt of the children still
# running when one is reached.
version: 1
rate_hz: 20
tree:
  sequence:
    - parallel:
        success: 2
        children:
          - wait: { seconds: 0.1 }
          - wait: { seconds: 0.2 }
          - wait: { seconds: 0.3 }
    - fallback:
        - parallel:
            children:
              - wait: { seconds: 0.3 }
              - sequence:
                  - wait: { seconds: 0.15 }
                  - always_failure
        - parallel:
            success: -1
            children:
              - wait: { seconds: 0.05 }
              - always_success
    - parallel:
        success: 1
        failure: 2
        children:
          - always_failure
          - wait: { seconds: 0.1 }
          - wait: { seconds: 0.4 }
