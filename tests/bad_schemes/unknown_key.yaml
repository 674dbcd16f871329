# Bad scheme: 'trucation' is a misspelling of 'truncation'.
name: unknown_key
description: Misspells a top-level key.
orders: {v: 1, w: 1, phi: 1, mu: 1/2}
trucation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}
