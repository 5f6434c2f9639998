# The defend on the 7-DoF iiwa14 with a learned catch: models/defend.onnx, the planar arm's
# cloned and DAgger-trained defend (trees/hockey_defend_learned.yaml), unchanged. It reads the
# puck, where the puck model has it cross the catch line at x = -0.6, the last reference in the
# frame of the puck's motion, the mallet and that reference, and commands the next mallet
# reference on the table; the iiwa's IK, interpolator, limiter, safety filter and PD take it from
# there. Once the puck rests in the robot's half, the scripted `ready` takes the mallet home.
version: 1
task: hockey
rate_hz: 50
world: { scene: ../scenes/iiwa_hockey.yaml, task: defend }
tree:
  sequence:
    - reactive_fallback:
        - reactive_sequence:
            - puck_in_own_half: {}
            - puck_slow: { speed: 0.1 }
        - policy:
            model: ../models/defend.onnx
            observation: puck_position, puck_velocity, puck_at_x-0.6, mallet_to_puck_line, mallet_position, mallet_velocity, mallet_reference
    - ready: {}
