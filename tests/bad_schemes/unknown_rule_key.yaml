# Bad scheme: 'equation' (singular) is not a rule key.
name: unknown_rule_key
description: Misspells a rule key.
orders: {v: 1, w: 1, phi: 1, mu: 1/2}
truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}
rules:
  - action: drop
    sources: [aero]
  - action: keep
    equation: [lag]
    through: 3
