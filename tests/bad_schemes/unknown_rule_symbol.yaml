# Bad scheme: 'v_tt' is neither an orderable symbol nor an argument.
name: unknown_rule_symbol
description: Unknown symbol in has_all.
orders: {v: 1, w: 1, phi: 1, mu: 1/2}
truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}
rules:
  - action: keep
    has_all: [v_tt, w_x]
    through: 3
