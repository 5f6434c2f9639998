# The hit task with an agent's strike (arbor.make_env, reward "hit" is seed 002's): each
# control period the agent reads the puck, the mallet and its last reference and commands the
# next reference (position and velocity) through the IK, interpolator, limiter, safety filter
# and PD chain. Once the puck is struck the scripted `ready` takes the mallet home. Run by
# run-tree (no agent attached), the cloned hit policy (`model`) acts.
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
        - agent:
            observation: puck_position, puck_velocity, mallet_position, mallet_velocity, mallet_reference
            model: ../models/hit.onnx
    - ready: {}
