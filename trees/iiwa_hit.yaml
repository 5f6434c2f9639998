# The hit on the 7-DoF iiwa14: strike the resting puck into the opponent's goal, then return home.
version: 1
task: hockey
rate_hz: 50
world: { scene: ../scenes/iiwa_hockey.yaml, task: hit }
tree:
  sequence:
    - hit: { speed: 1.2 }
    - ready: {}
