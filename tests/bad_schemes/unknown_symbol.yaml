# Bad scheme: 'phii' is a misspelling of the orderable symbol 'phi'.
name: unknown_symbol
description: Orders one symbol that does not exist.
orders:
  v: 1
  w: 1
  phii: 1
  mu: 1/2
truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}
