# Hodges–Ormiston elastic hingeless hover blade: the comparison case of seed 002 (Solaiman, "Dynamic modeling
# and stability analysis of a smart hingeless helicopter blade", Carleton 1999, Tables 4.5 and 4.6.1–4.6.3,
# after Hodges, Ref. 12) and reference/cases.md §2: uniform, untwisted cantilever, zero offsets, hover,
# completely coupled R = 1, rotating frequencies at zero pitch omega_v = 1.5, omega_w = 1.15, omega_phi = 2.5
# per rev; gamma = 5, sigma = 0.1, a = 2 pi, Cd0 = 0.01; collective swept 0 ... 0.3 rad.
# Not stated in cases.md §2, taken from the same Hodges–Ormiston hypothetical blade (seed 000 Table 4.1):
# k_m/R = 0.025, k_m1/k_m2 = 0, (k_A/k_m)^2 = 1.5, c/R = pi/40, four blades.
# Sweep the pitch with: --set flight.collective=0.3
description: Hodges–Ormiston hover blade, seed 002 comparison case (cases.md §2)
rotor:
  blades: 4
  lock_number: 5.0
  solidity: 0.1
  lift_slope: 6.283185307179586   # 2 pi
  profile_drag: 0.01
  precone: 0.0
  hub_radius: 0.0
blade:
  structure: elastic
  lag_frequency: 1.5
  flap_frequency: 1.15
  torsion_frequency: 2.5
  coupling: 1.0
  chord: 0.07853981633974483      # pi/40
  mass_radius_of_gyration: 0.025
  inertia_ratio: 0.0
  tension_torsion: 1.5
  twist: 0.0
  modes: {flap: 2, lag: 2, torsion: 2}
flight:
  collective: 0.0
  advance_ratio: 0.0
aero:
  reversed_flow: false
  inflow: uniform
analysis:
  scheme: hodges_dowell
