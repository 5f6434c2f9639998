# The stacking expert as a reactive tree, for DAgger's labels: every control period it picks the
# primitive from the scene alone (what is held, where the grip point is), never from how far a
# sequence has got, so the label of a state the learner drove into is the same as it would be
# had the expert driven there. The pick hands over to the place, as trees/stack_demo.yaml does,
# once the gripper has been commanded closed for 70 control periods.
#   run-tree trees/stack_learned.yaml --record DIR --expert trees/stack_reactive.yaml
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/stack.yaml
  placement: { range_m: 0.08 }
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
blackboard: { source: cubeA, target: cubeB }
tree:
  sequence:
    - reactive_fallback:
        - gripper_closed_for: { ticks: 70 }
        - subtree: pick
          object: "{source}"
    - subtree: place
      object: "{source}"
      on: "{target}"
subtrees:
  # Each branch's action is kept running when it finishes: only the conditions choose, each tick.
  pick:
    reactive_fallback:
      # Held, and the fingers have had time to settle: lift to 15 cm and stay there.
      - reactive_sequence:
          - holding: { object: "{object}" }
          - gripper_closed_for: { ticks: 4 }
          - keep_running_until_failure:
              child:
                ascend: { height: 0.15, holding: "{object}" }
      # At the cube's centre: close on it.
      - reactive_sequence:
          - descended: { onto: "{object}" }
          - keep_running_until_failure: { child: { grasp: { object: "{object}" } } }
      # Closed on nothing, or closed away from the cube: open.
      - reactive_sequence:
          - gripper_closed_for: { ticks: 1 }
          - inverter: { child: { holding: { object: "{object}" } } }
          - keep_running_until_failure: { child: { ungrasp: {} } }
      # Over it: go down onto it (descend squares the fingers first).
      - reactive_sequence:
          - over: { object: "{object}", tolerance: 0.01 }
          - keep_running_until_failure: { child: { descend: { onto: "{object}" } } }
      - keep_running_until_failure:
          child:
            prime: { above: "{object}", height: 0.10 }
  # Succeeds once the cube rests on the target, released, and the grip point is back up.
  place:
    reactive_fallback:
      # Released on the target: back up, clear of it.
      - reactive_sequence:
          - on_top: { object: "{object}", on: "{on}" }
          - inverter: { child: { holding: { object: "{object}" } } }
          - ascend: { height: 0.15 }
      # Resting on it, or just above it where descend stops, still held: let go.
      - reactive_sequence:
          - reactive_fallback:
              - on_top: { object: "{object}", on: "{on}" }
              - descended: { onto: "{on}", carrying: "{object}" }
          - keep_running_until_failure: { child: { ungrasp: {} } }
      # Held over the target: go down onto it.
      - reactive_sequence:
          - over: { object: "{on}", carrying: "{object}", tolerance: 0.01 }
          - keep_running_until_failure:
              child:
                descend: { onto: "{on}", carrying: "{object}" }
      - keep_running_until_failure:
          child:
            prime: { above: "{on}", height: 0.14, carrying: "{object}" }
