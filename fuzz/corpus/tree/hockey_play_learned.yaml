# Air hockey played with the learned strike and catch: trees/hockey_play.yaml with its `hit` and
# `defend` leaves replaced by models/hit_play.onnx and models/defend.onnx (cloned from the
# scripted leaves), chosen by the same conditions; `ready` still takes the mallet home. The
# learned strike starts from home, as its demonstrations did (the scripted hit plans from wherever
# the catch left the mallet; a network meets the puck from there poorly), and is models/hit.onnx
# fine-tuned on the strikes of trees/hockey_play_demo.yaml, the pucks a catch leaves (docs/learned.md).
version: 1
task: hockey
rate_hz: 50
world: { scene: ../scenes/hockey.yaml, task: play, serves: 5 }
tree:
  keep_running_until_failure:
    force_success:
      reactive_fallback:
        - reactive_sequence:
            - puck_approaching: { speed: 0.1 }
            - policy:
                model: ../models/defend.onnx
                observation: puck_position, puck_velocity, puck_at_x-0.6, mallet_to_puck_line, mallet_position, mallet_velocity, mallet_reference
        - reactive_sequence:
            - puck_in_own_half: {}
            - puck_slow: { speed: 0.3 }
            - sequence:
                - ready: {}
                - policy:
                    model: ../models/hit_play.onnx
                    observation: puck_position, puck_velocity, mallet_position, mallet_velocity, mallet_reference
        - ready: {}
