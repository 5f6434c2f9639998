# The learned leaves of trees/stack_learned.yaml with scripted fallbacks. Each learned subtask
# runs under a time limit; if its policy fails (the guard refused an action), runs out of time,
# or hands over without the cube in hand, the scripted subtask takes over from wherever the
# robot is: the primitives are closed-loop, so any state a policy leaves behind is a start. The
# scripted place is retried as in trees/stack_recover.yaml (a dropped cube is picked up again).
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
    - fallback:
        - sequence:
            - timeout:
                seconds: 8.0
                child:
                  reactive_fallback:
                    - gripper_closed_for: { ticks: 70 }
                    - policy:
                        model: ../models/pick.onnx
                        observation: ee_to_cubeA, gripper_fingers, grip_height
                        align: cubeA
            - holding: { object: "{source}" }
        - subtree: scripted_pick
          object: "{source}"
    - fallback:
        - timeout:
            seconds: 6.0
            child:
              reactive_fallback:
                - sequence:
                    - on_top: { object: "{source}", on: "{target}" }
                    - inverter:
                        child:
                          holding: { object: "{source}" }
                - policy:
                    model: ../models/place.onnx
                    observation: ee_to_cubeB, gripper_fingers
        - retry:                              # scripted, as trees/stack_recover.yaml
            n: 3
            child:
              fallback:
                - timeout:
                    seconds: 8.0
                    child:
                      sequence:                   # still in hand: place it
                        - holding: { object: "{source}" }
                        - subtree: place
                          object: "{source}"
                          on: "{target}"
                - sequence:                       # dropped or stalled: pick it up again,
                    - subtree: scripted_pick      # then fail so the retry places it
                      object: "{source}"
                    - always_failure
subtrees:
  scripted_pick:
    sequence:
      - ungrasp: {}
      - ascend: { height: 0.12 }
      - subtree: pick
        object: "{object}"
