# The Air Hockey Challenge's own `3dof-hit` and `3dof-defend` envs (github.com/AirHockeyChallenge/air_hockey_challenge,
# commit 973b654; MuJoCo), seen from outside: the challenge simulates this table, arbor does not.
# The base scene is arbor's model of the same table (the planar arm's URDF, the table, the
# puck's radius and motion model, the joint PD chain's limiter and safety filter), which the
# leaves already know; this file adds where each of the challenge's observations is and what
# action it takes. Run a tree against it with `python -m arbor.air_hockey TREE` (docs/worlds.md).
kind: hockey
scene: ../hockey.yaml
# The challenge's puck as its env moves it (measured there: python/arbor/tools/measure_air_hockey_puck.py),
# which the leaves' puck model predicts with. arbor's own table keeps the baseline agent's filter's
# numbers (0.2125 and 0.2562 /s, 0.79), which this commit's MuJoCo model does not match: its
# 0.005 N s/m slide damping on the 0.01 kg puck decays the velocity at 0.5 /s on both axes, and
# its rims return 0.72-0.75 of the normal speed.
puck_damping: [0.5, 0.5, 0.4]
rim_restitution: 0.74
outside:
  world: Air Hockey Challenge 3dof (commit 973b654)
  # The challenge observes in its robot's base frame: the base stands at (-1.51, 0) on the table.
  frame_origin: [-1.51, 0.0]
  observation:                       # its 12-vector: puck x y yaw, puck vx vy ω, q1..q3, dq1..dq3
    puck_position: { key: obs, index: [0, 1] }
    puck_velocity: { key: obs, index: [3, 4] }
    joint_positions: { key: obs, index: [6, 7, 8] }
    joint_velocities: { key: obs, index: [9, 10, 11] }   # low-pass filtered by the challenge
  # Its default action (interpolation order 3): the desired joint positions and velocities at
  # the end of the coming 20 ms, which it interpolates with a cubic and tracks with its PD.
  command: { level: joint_reference }
