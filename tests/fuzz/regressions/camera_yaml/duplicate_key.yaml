camera:
  fx: 500
  fx: 600
