# Bad scheme: a truncation order below zero.
name: negative_truncation
description: Truncates flap at a negative order.
orders: {v: 1, w: 1, phi: 1, mu: 1/2}
truncation:
  flap: -1
  lag: 2
  torsion: 3
  axial: 1
  hub: 2
