# The Air Hockey Challenge's own `7dof-hit`, `7dof-defend` and `7dof-prepare` envs (its KUKA
# LBR iiwa14; github.com/AirHockeyChallenge/air_hockey_challenge, commit 973b654; MuJoCo), seen
# from outside: the challenge simulates this table, arbor does not. The base scene is arbor's
# model of the same arm and table (scenes/iiwa_hockey.yaml: the URDF generated from the
# challenge's MJCF, its gains, the IK, the limiter and safety filter with the height and link
# constraints); this file adds where each of the challenge's observations is and what action it
# takes. Run a tree against it with `python -m arbor.air_hockey TREE` (docs/worlds.md).
kind: hockey
scene: ../iiwa_hockey.yaml
# The challenge's puck as its env moves it: the same table.xml as the 3-DoF envs
# (scenes/air_hockey_challenge/3dof.yaml has the measurement).
puck_damping: [0.5, 0.5, 0.4]
rim_restitution: 0.74
outside:
  world: Air Hockey Challenge 7dof (commit 973b654)
  # The challenge observes in its robot's base frame: the base stands at (-1.51, 0) on the table.
  frame_origin: [-1.51, 0.0]
  observation:                       # its 20-vector: puck x y yaw, puck vx vy ω, q1..q7, dq1..dq7 (7dof-hit adds the opponent's mallet)
    puck_position: { key: obs, index: [0, 1] }
    puck_velocity: { key: obs, index: [3, 4] }
    joint_positions: { key: obs, index: [6, 7, 8, 9, 10, 11, 12] }
    joint_velocities: { key: obs, index: [13, 14, 15, 16, 17, 18, 19] }   # low-pass filtered by the challenge
  # Its default action (interpolation order 3): the desired joint positions and velocities at
  # the end of the coming 20 ms, which it interpolates with a cubic and tracks with its PD.
  command: { level: joint_reference }
