# Bad scheme: a rational with denominator zero.
name: zero_denominator
description: Division by zero in an order.
orders:
  v: 1
  w: 1
  phi: 1
  mu: 1/0
truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}
