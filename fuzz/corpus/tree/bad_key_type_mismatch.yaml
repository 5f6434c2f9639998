version: 1
blackboard:
  delay_s: fast
tree:
  wait: {seconds: "{delay_s}"}
