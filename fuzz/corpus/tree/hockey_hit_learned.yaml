# The hit task with a learned strike: the `hit` leaf of trees/hockey_hit.yaml distilled into a
# network (python/arbor/training/train_bc.py on its `hit` frames). Each control period it reads the puck, the
# mallet and the mallet's last reference and commands the next reference (position and
# velocity) through the same IK, interpolator, limiter and PD chain. Once the puck is struck
# (faster than 0.3 m/s) the scripted `ready` takes the mallet home, as in the scripted tree.
version: 1
task: hockey
rate_hz: 50
world: { scene: ../scenes/hockey.yaml, task: hit }
tree:
  sequence:
    - reactive_fallback:
        - inverter:
            child:
              puck_slow: { speed: 0.3 }
        - policy:
            model: ../models/hit.onnx
            observation: puck_position, puck_velocity, mallet_position, mallet_velocity, mallet_reference
    - ready: {}
