# The prepare task on the 7-DoF iiwa14 (the challenge's 7dof-prepare): push a puck resting
# against the own side rim or in an own corner to rest within a hit's width, then return home.
version: 1
task: hockey
rate_hz: 50
world: { scene: ../scenes/iiwa_hockey.yaml, task: prepare }
tree:
  sequence:
    - prepare: {}
    - ready: {}
