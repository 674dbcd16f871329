# Bad scheme: 'gravity' is not a source.
name: bad_source
description: Unknown source in a rule.
orders: {v: 1, w: 1, phi: 1, mu: 1/2}
truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}
rules:
  - action: drop
    sources:
      - aero
      - gravity
