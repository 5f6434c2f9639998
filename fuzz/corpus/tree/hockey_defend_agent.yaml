# The defend task with an agent's catch (arbor.make_env / VecEnv, reward "goal": 1 when the puck
# ends stopped in the own half): trees/hockey_defend_learned.yaml with its `policy` leaf made an
# `agent`, so python/arbor/training/finetune_rl.py can fine-tune the cloned catch by PPO inside the tree. Each
# control period the agent reads what the learned defend reads (the puck, its crossing of the
# catch line, the aim, the mallet and its last reference) and commands the next reference
# (position and velocity) through the IK, interpolator, limiter, safety filter and PD chain;
# once the puck rests in the robot's half the scripted `ready` takes the mallet home.
# Run by run-tree (no agent attached), the committed learned defend (`model`) acts.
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
        - agent:
            observation: puck_position, puck_velocity, puck_at_x-0.6, mallet_to_puck_line, mallet_position, mallet_velocity, mallet_reference
            model: ../models/defend.onnx
    - ready: {}
