# Engine-only: Repeat, RetryUntilSuccessful, KeepRunningUntilFailure and RunOnce, with children
# that finish in the tick they start and children that run.
version: 1
rate_hz: 20
tree:
  sequence:
    - repeat:
        n: 3
        child:
          wait: { seconds: 0.1 }
    - repeat:
        n: 2
        child:
          always_success
    - force_success:
        retry:
          n: 3
          child:
            always_failure
    - force_success:
        retry:
          n: 2
          child:
            sequence:
              - wait: { seconds: 0.1 }
              - always_failure
    - repeat:
        n: 2
        child:
          sequence:
            - run_once:
                wait: { seconds: 0.1 }
            - wait: { seconds: 0.05 }
    - force_success:
        keep_running_until_failure:
          sequence:
            - wait: { seconds: 0.1 }
            - run_once:
                always_success
            - inverter:
                run_once:
                  always_success
