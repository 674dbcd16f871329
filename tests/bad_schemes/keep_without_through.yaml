# Bad scheme: a keep rule must say up to which order it re-admits terms.
name: keep_without_through
description: Keep rule without 'through'.
orders: {v: 1, w: 1, phi: 1, mu: 1/2}
truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}
rules:
  - action: drop
    has_any: [mu]
  - action: keep
    equations: [lag, torsion]
    has_all: [v_t, w_x]
