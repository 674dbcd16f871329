# Bad scheme: 'kep' is not an action.
name: bad_action
description: Misspelt action.
orders: {v: 1, w: 1, phi: 1, mu: 1/2}
truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}
rules:
  - action: kep
    through: 3
