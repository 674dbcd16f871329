# Bad scheme: 'w' is given twice.
name: duplicate_key
description: Duplicate symbol in orders.
orders:
  v: 1
  w: 1
  phi: 1
  w: 2
  mu: 1/2
truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}
