name: bad
tracker:
  features:
    detectors: [orb, nosuch]
  pnp:
    max_iterations: -3
  unknown_key: 1
