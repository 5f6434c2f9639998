# The defend task with a learned catch: the `defend` leaf of trees/hockey_defend.yaml, with its
# catch line at x = -0.6, distilled into a network by cloning and DAgger (python/arbor/training/dagger_defend.py,
# docs/learned.md; python/arbor/training/train_bc.py on its `defend` frames, as models/hit.onnx for the hit). Each
# control period it reads the puck, where and when the puck model has it cross the catch line
# (`puck_at_x-0.6`), the last reference in the frame of the puck's motion (`mallet_to_puck_line`,
# the aim), the mallet and that reference, and commands the next reference (position and
# velocity) through the same IK, interpolator, limiter, safety filter and PD chain. Once the puck rests in the robot's half, the scripted `ready` takes the
# mallet home, as in the scripted tree.
version: 1
task: hockey
rate_hz: 50
world: { scene: ../scenes/hockey.yaml, task: defend }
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
