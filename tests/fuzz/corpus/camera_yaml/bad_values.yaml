camera:
  fx: -1
  fy: nan
  width: 0
  extra: 1
