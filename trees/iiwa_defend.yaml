# The defend on the 7-DoF iiwa14: meet the incoming puck and take its speed out, in the own half.
version: 1
task: hockey
rate_hz: 50
world: { scene: ../scenes/iiwa_hockey.yaml, task: defend }
tree:
  sequence:
    - defend: { x_catch: -0.3 }
    - ready: {}
