# The hit task on the 7-DoF iiwa14 with a learned strike: models/hit.onnx (the planar arm's
# cloned hit, trees/hockey_hit_learned.yaml) fine-tuned on 3,000 scripted hits of
# trees/iiwa_hit.yaml (docs/learned.md has the commands). It commands the next mallet reference
# on the table, as on the planar arm; the iiwa's IK, interpolator, safety filter and PD take it
# from there. Once the puck is struck the scripted `ready` takes the mallet home.
version: 1
task: hockey
rate_hz: 50
world: { scene: ../scenes/iiwa_hockey.yaml, task: hit }
tree:
  sequence:
    - reactive_fallback:
        - inverter:
            child:
              puck_slow: { speed: 0.3 }
        - policy:
            model: ../models/iiwa_hit.onnx
            observation: puck_position, puck_velocity, mallet_position, mallet_velocity, mallet_reference
    - ready: {}
