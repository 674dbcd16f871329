# Bad scheme: no order for 'phi'.
name: missing_order
description: Leaves out one orderable symbol.
orders:
  v: 1
  w: 1
  mu: 1/2
truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}
