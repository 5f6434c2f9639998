# The learned choice of trees/hockey_play_choose.yaml on the challenge's 7-DoF iiwa14 (issue 36
# §2): the same network, trained on the planar arm's play, reads the same table-plane features
# (the puck and the mallet) and picks among the same scripted leaves, which plan on the table
# plane for either arm. Its scripted counterpart is trees/iiwa_play.yaml.
version: 1
task: hockey
rate_hz: 50
world: { scene: ../scenes/iiwa_hockey.yaml, task: play, serves: 5 }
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
