# Bad scheme, a floating-point exponent as an order.
name: exponent_order
description: bad input
orders: {v: 1e400, w: 1, phi: 1, u_F: 2, N: 0, theta: 0, twist: 0, lambda: 1, mass: 0, e_g: 1, k_m1: 1, k_m2: 1, EI_y: 0, EI_z: 0, EI_yz: 0, GJ: 2, e_A: 1, k_A: 1, precone: 1, lock: 0, cd0: 1, chord: 1, x_A: 1, mu: 1/2}
truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}
