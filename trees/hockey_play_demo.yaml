# The scripted play as the demonstrator of the learned play's strike (models/hit_play.onnx):
# trees/hockey_play.yaml with the catch on the learned defend's line (x_catch: -0.6) and the
# strike started from home, as trees/hockey_play_learned.yaml starts its own. Its hits are the
# states the learned strike meets in play: a puck the catch left drifting, the mallet at home.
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
            - defend: { x_catch: -0.6, rebounds: false }
        - reactive_sequence:
            - puck_in_own_half: {}
            - puck_slow: { speed: 0.3 }
            - sequence:
                - ready: {}
                - hit: { speed: 1.2 }
        - ready: {}
