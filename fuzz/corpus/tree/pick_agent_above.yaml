# Seed 001's pick slot as it tested its subtasks (§4.3: "we use the Operational Space Controller
# to move the robot to the desired starting location of the sub-task and then use the agent's
# policy"): a scripted `prime` brings the grip point 10 cm above cubeA, the wrist held in its
# start orientation (`align: false`), then the agent descends, grasps and lifts (dx, dy, dz,
# grip). Placement ±0.15 m. Success: cubeA held 5 cm up. trees/pick_agent_seed001.yaml is the
# same slot from the start pose.
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/stack.yaml
  placement: { range_m: 0.15 }
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
  horizon: 200                # 10 s: the scripted pick takes about 2.5 s
  goal:
    condition:
      all:
        - holding: { object: cubeA }
        - lifted: { object: cubeA, height: 0.05 }
    hold_s: 0
tree:
  sequence:
    - prime: { above: cubeA, height: 0.10, align: false }
    - reactive_fallback:
        - sequence:
            - holding: { object: cubeA }
            - lifted: { object: cubeA, height: 0.05 }
        - agent:
            observation: ee_to_cubeA, gripper_fingers, grip_height
            action: dx, dy, dz, grip
            model: ../models/pick_sac.onnx   # run by run-tree when no agent is attached
