# Bad scheme: an order that is not a number.
name: bad_rational
description: Non-numeric order.
orders:
  v: 1
  w: 1
  phi: 1
  mu: abc
truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}
