scene: hockey.yaml
serves: 3
