# The stacking expert that labels DAgger's frames in a world the learner drives
# (arbor.training.dagger_robosuite): trees/stack_reactive.yaml's pick and place, chosen by where
# cubeA is, at the top too. stack_reactive's sequence remembers that it has handed over to the
# place, so once a learner has closed the hand on nothing (its hand-over, like the cloned
# stack's, is the gripper closed for 70 periods) it labels "let go over cubeB" for as long as the
# episode lasts, and those frames teach the place to hover; and a choice that counts the
# learner's closing commands flips with a learner's gripper. Here the place runs while cubeA is
# off the table (3 cm up: in the hand, or on cubeB), the pick everywhere else.
#   python -m arbor.robosuite trees/stack_cloned.yaml --record DIR --expert trees/stack_labeller.yaml
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/stack.yaml
  placement: { range_m: 0.15 }
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
include: [stack_reactive.yaml]
blackboard: { source: cubeA, target: cubeB }
tree:
  reactive_fallback:
    - reactive_sequence:
        - lifted: { object: "{source}", height: 0.03 }
        - subtree: place
          object: "{source}"
          on: "{target}"
    - subtree: pick
      object: "{source}"
