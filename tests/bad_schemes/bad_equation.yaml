# Bad scheme: 'torsional' is not an equation name.
name: bad_equation
description: Unknown equation in a rule.
orders: {v: 1, w: 1, phi: 1, mu: 1/2}
truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}
rules:
  - action: keep
    equations: [lag, torsional]
    through: 3
