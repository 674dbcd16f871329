# Small perturbations about the undeformed blade: the Hodges-Dowell orders, but every term of polynomial
# degree above one in the blade fields (v, w, phi, their slopes, rates and u_F) is dropped. What remains is
# the classical linear rotating-beam theory with pitch, precone, offsets and quasi-steady airloads.
name: linear
description: >
  Linear equations: Hodges-Dowell orders with max_field_degree 1 (no products of deflections).
orders:
  v: 1
  w: 1
  phi: 1
  u_F: 2
  N: 0
  theta: 0
  twist: 0
  lambda: 1
  mass: 0
  e_g: 1
  k_m1: 1
  k_m2: 1
  EI_y: 0
  EI_z: 0
  EI_yz: 0
  GJ: 2
  e_A: 1
  k_A: 1
  precone: 1
  lock: 0
  cd0: 1
  chord: 1
  x_A: 1
  mu: 1/2
truncation:
  flap: 2
  lag: 2
  torsion: 3
  axial: 1
  hub: 2
max_field_degree: 1
rules:
  - action: keep
    equations: [flap, lag]
    sources: [inertial, elastic, tension]
    has_any: [phi, phi_x, phi_t, phi_tt]
    through: 3
    why: "flap/lag partners of the torsion terms (torsion is kept one order further)"
  - action: keep
    equations: [axial]
    sources: [inertial]
    has_any: [phi, phi_x, phi_t, phi_tt]
    through: 2
    why: "axial partners of the torsion terms that contain u_F"
