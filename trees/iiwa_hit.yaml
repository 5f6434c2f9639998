# The hit on the 7-DoF iiwa14: strike the puck into the opponent's goal, then return home.
# Written for the challenge's own 7dof-hit as well as arbor's hit task: there the puck starts
# sliding at up to 0.5 m/s, often back toward the own end (arbor's starts it at rest), and the
# strike is planned for a puck at rest: each attempt waits until the puck is slower than
# 5 cm/s (`retry` over the condition yields Running between attempts, once a tick), strikes, and
# when no strike fits (a puck left against the end rim or in a corner) pushes it to where one
# does and tries again.
version: 1
task: hockey
rate_hz: 50
world: { scene: ../scenes/iiwa_hockey.yaml, task: hit }
tree:
  sequence:
    - retry:
        n: 4
        child:
          sequence:
            - retry:
                n: -1
                child:
                  puck_slow: { speed: 0.05 }
            - fallback:
                - hit: { speed: 1.2 }
                - force_failure:
                    prepare: {}
    - ready: {}
