# Demonstrations for trees/stack_learned.yaml: the scripted expert of trees/stack.yaml, its pick
# subtask holding the cube at lift height until the gripper has been commanded closed for 70
# control periods, the moment the learned tree hands over to the place policy. Recorded with
# `run-tree trees/stack_demo.yaml --episodes 2400 --record DIR`; also the DAgger expert.
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/stack.yaml
  placement: { range_m: 0.08 }
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
blackboard: { source: cubeA, target: cubeB }
include: [pick.yaml, place.yaml]
tree:
  sequence:
    - subtree: pick_and_hold
      object: "{source}"
    - subtree: place
      object: "{source}"
      on: "{target}"
subtrees:
  pick_and_hold:
    sequence:
      - subtree: pick
        object: "{object}"
      - reactive_fallback:
          - gripper_closed_for: { ticks: 70 }
          - keep_running_until_failure:
              child:
                ascend: { height: 0.15, holding: "{object}" }
