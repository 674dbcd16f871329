# Rigid, spring-restrained flap-lag blade in hover, torsionally rigid: the rigid-blade model of
# reference/cases.md §4 (nu_beta^2 = 1 + (3/2) e/(1-e) + K_beta/(I_beta Omega^2), nu_zeta^2 = (3/2) e/(1-e)
# + K_zeta/(I_zeta Omega^2)), the root-spring idealisation of Ormiston & Hodges cited in seed 000 (Ch. 1.2.1,
# ref. [9]), with the frequencies and rotor data of the Hodges–Ormiston hover blade (cases.md §2):
# nu_beta = 1.15, nu_zeta = 1.5, e = 0, completely coupled R = 1, gamma = 5, sigma = 0.1, a = 2 pi, Cd0 = 0.01,
# c/R = pi/40, four blades.
# Sweep the pitch with: --set flight.collective=0.3
description: Rigid spring-restrained flap-lag blade, hover (cases.md §4 with the cases.md §2 frequencies)
rotor:
  blades: 4
  lock_number: "5[2J"
  solidity: 0.1
  lift_slope: 6.283185307179586   # 2 pi
  profile_drag: 0.01
  precone: 0.0
blade:
  structure: rigid
  hinge_offset: 0.0
  flap_frequency: 1.15
  lag_frequency: 1.5
  torsion: rigid
  coupling: 1.0
  chord: 0.07853981633974483      # pi/40
  twist: 0.0
flight:
  collective: 0.0
  advance_ratio: 0.0
aero:
  reversed_flow: false
  inflow: uniform
analysis:
  scheme: hodges_dowell
