version: 1
tree:
  parallel:
    success: 3
    children: [always_success, always_success]
