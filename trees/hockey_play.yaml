# Seed 002's planned hierarchy, built: each tick the tree decides between defending an incoming
# puck, hitting a slow one in the own half into the opponent's goal, and getting ready. The
# scene's server sends `serves` pucks from the defend distribution, one after another.
version: 1
task: hockey
rate_hz: 50
world: { scene: ../scenes/hockey.yaml, task: play, serves: 5 }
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
            - hit: { speed: 1.2 }
        - ready: {}
