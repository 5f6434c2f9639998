# Seed 002's play with a learned choice (issue 36 §2): each tick a network reads the puck and the
# mallet and picks which of the scripted leaves runs (defend, hit, prepare or ready); the one it
# leaves is halted. The scripted choice of trees/hockey_play.yaml was cloned into the network and
# the choice then trained with PPO inside this running tree (python/arbor/training/train_choice.py,
# docs/hockey.md). Under arbor.make_env the choice is the agent's discrete action.
version: 1
task: hockey
rate_hz: 50
world: { scene: ../scenes/hockey.yaml, task: play, serves: 5 }
tree:
  keep_running_until_failure:
    force_success:
      choose:
        rechoose: tick
        observation: puck_position, puck_velocity, mallet_position, mallet_velocity
        model: ../models/play_choice.onnx
        children:
          - defend: { x_catch: -0.3, rebounds: false }
          - hit: { speed: 1.2 }
          - prepare: {}
          - ready: {}
