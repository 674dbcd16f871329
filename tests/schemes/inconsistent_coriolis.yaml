# DELIBERATELY INCONSISTENT (a test input; without accept_inconsistency, so rotorgen refuses it): Hodges-Dowell, but the precone Coriolis term of the flap equation is dropped
# nonuniform rotor blades", NASA TN D-7818 (1974): bending slopes, elastic twist, precone, offsets and
# radii of gyration are small, O(eps); terms of O(eps^2) relative to the leading terms of each equation are
# dropped. Forward-flight quantities follow seed 001: advance ratio O(eps^(1/2)) so that mu^2 terms of the
# flap equation survive, inflow O(eps).
name: inconsistent_coriolis
description: >
  Hodges-Dowell moderate-deflection ordering (NASA TN D-7818): keep terms through O(eps^2) in the flap and
  lag equations (leading order eps) and through O(eps^3) in the torsion equation (leading order eps^2).
orders:
  v: 1            # lag deflection and slopes
  w: 1            # flap deflection and slopes
  phi: 1          # elastic twist
  u_F: 2          # axial foreshortening, quadratic in the slopes
  N: 0            # axial force (centrifugal tension)
  theta: 0        # pitch: not small
  twist: 0        # pretwist rate
  lambda: 1       # inflow ratio
  mass: 0
  e_g: 1          # center-of-mass offset
  k_m1: 1
  k_m2: 1
  EI_y: 0
  EI_z: 0
  EI_yz: 0
  GJ: 2           # torsional stiffness ~ m k_m^2 omega_phi^2
  e_A: 1          # tension-center offset
  k_A: 1
  precone: 1
  lock: 0
  cd0: 1
  chord: 1
  x_A: 1          # aerodynamic-center offset
  mu: 1/2         # advance ratio
truncation:
  flap: 2
  lag: 2
  torsion: 3
  axial: 1
  hub: 2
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
  - action: drop
    equations: [flap]
    has_all: [precone, v_t]
    why: "drops the flap partner of the lag Coriolis term 2 m beta_pc w_t"
