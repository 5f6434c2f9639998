# The scripted defend of trees/hockey_defend.yaml as DAgger's expert: `reactive: true` makes the
# catch planner plan every control period from the reference last commanded, and rejoin a kept
# plan (the committed catch) from there. Ticked in shadow (`run-tree --expert`), its action is
# then the way on from where the learner took the mallet, a function of the state, not the rest
# of a plan the learner left. Alone it defends as the plain tree does (920 / 1,000 against 930 on
# seed 0) at a third of its speed.
version: 1
task: hockey
rate_hz: 50
world: { scene: ../scenes/hockey.yaml, task: defend }
tree:
  sequence:
    - defend: { x_catch: -0.3, reactive: true }
    - ready: {}
