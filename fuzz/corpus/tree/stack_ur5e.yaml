# The stack, run by the UR5e with a Robotiq 2F-85 (scenes/ur5e_stack.yaml): trees/stack.yaml's tree unchanged.
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/ur5e_stack.yaml
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
blackboard: { source: cubeA, target: cubeB }
include: [pick.yaml, place.yaml]
tree:
  sequence:
    - subtree: pick
      object: "{source}"
    - subtree: place
      object: "{source}"
      on: "{target}"
