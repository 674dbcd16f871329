# Reddy & Warmbrodt (seed 001, after Ref. 4 of that paper): "all the O(eps^2) terms, compared to O(1), except
# those that contribute to lead-lag and torsion damping, are neglected. Nonlinear rate products are retained
# since they contribute to the linearized stability analysis." The Hodges-Dowell orders, plus keep rules
# that re-admit, one order higher, the aerodynamic rate terms of the lag and torsion equations and the
# aerodynamic products of rates.
name: reddy_warmbrodt
description: >
  Seed 001 (HESL in forward flight): Hodges-Dowell truncation, except that aerodynamic terms feeding lag and
  torsion damping are kept one order higher, and nonlinear rate products are kept.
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
rules:
  - action: keep
    equations: [lag]
    sources: [aero]
    has_any: [v_t, v_xt, w_t, w_xt, phi_t]
    through: 3
    why: "aerodynamic lag damping"
  - action: keep
    equations: [torsion]
    sources: [aero]
    has_any: [v_t, v_xt, w_t, w_xt, phi_t]
    through: 4
    why: "aerodynamic torsion damping"
  - action: keep
    equations: [flap, lag]
    sources: [aero]
    has_any: [v_t, v_xt, w_t, w_xt, phi_t]
    min_degree: 2
    through: 3
    why: "nonlinear rate products"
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
