# Bad scheme: no truncation order for the hub loads.
name: missing_truncation
description: Leaves out one truncation entry.
orders: {v: 1, w: 1, phi: 1, mu: 1/2}
truncation:
  flap: 2
  lag: 2
  torsion: 3
  axial: 1
