# An engine-only tree: runs on the clock alone (no world), to show the format and the tick log.
version: 1
rate_hz: 20
blackboard:
  settle_s: 0.25
tree:
  sequence:
    - subtree: warm_up
      pause: "{settle_s}"
    - fallback:
        - always_failure
        - timeout:
            seconds: 1.0
            child:
              wait: { seconds: 0.5 }
    - retry:
        n: 3
        child:
          parallel:
            success: 1
            children:
              - wait: { seconds: 0.1 }
              - wait: { seconds: 2.0 }
subtrees:
  warm_up:
    sequence:
      - wait: { seconds: "{pause}" }
      - always_success
