# Play on the 7-DoF iiwa14: each tick defend an approaching puck, hit a slow one in the own half,
# push one no strike fits (against the own side rim, in an own corner) to where one does, or get
# ready. The scene's server sends `serves` pucks from the defend distribution.
version: 1
task: hockey
rate_hz: 50
world: { scene: ../scenes/iiwa_hockey.yaml, task: play, serves: 5 }
tree:
  keep_running_until_failure:
    force_success:
      reactive_fallback:
        - reactive_sequence:
            - fallback:
                - puck_approaching: { speed: 0.1 }
                - puck_heading_in: {}
            - defend: { x_catch: -0.3, rebounds: false }
        - reactive_sequence:
            - puck_in_own_half: {}
            - puck_slow: { speed: 0.3 }
            - fallback:
                - hit: { speed: 1.2 }
                - prepare: {}
        - ready: {}
