scene: /dev/zero
