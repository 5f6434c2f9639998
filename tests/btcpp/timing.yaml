# Engine-only: Delay, and a Timeout that halts its running child.
version: 1
rate_hz: 20
tree:
  sequence:
    - delay:
        seconds: 0.2
        child:
          always_success
    - fallback:
        - timeout:
            seconds: 0.2
            child:
              wait: { seconds: 0.5 }
        - delay:
            seconds: 0.1
            child:
              wait: { seconds: 0.1 }
    - timeout:
        seconds: 0.5
        child:
          sequence:
            - wait: { seconds: 0.2 }
            - wait: { seconds: 0.2 }
