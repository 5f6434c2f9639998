scene: stack.yaml
--world
placement.range_m=0.1
