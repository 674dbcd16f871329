# Soft-inplane elastic hingeless blade in forward flight with propulsive trim: seed 001 (flap-lag-torsion
# stability of an elastic rotor blade in forward flight with dynamic inflow, symbolic/FORTRAN derivation),
# "Results and Discussion", as collected in reference/cases.md §1: uniform blade, zero twist, zero precone,
# zero offsets; reversed flow neglected; two rotating modes per field; propulsive trim with C_W/sigma = 0.07
# and f = 0.01 pi R^2; c/R = 0.07854, gamma = 5, sigma = 0.1, a = 2 pi, Cd0 = 0.01, k_m1/k_m2 = 0 (as read
# from the OCR), k_m/R = 0.025, (k_A/k_m)^2 = 1.5; soft inplane omega_v = 0.7.
# Not stated in the seed (cases.md §1, from the hover literature it cites): omega_w = 1.15, omega_phi = 5.0.
# The text says three blades although c/R and sigma imply four: sigma = 0.1 is kept and b = 3 is stated here.
# The seed uses R = 0 and R = 1 (here 1; --set blade.coupling=0), sweeps the advance ratio (here 0.3;
# --set flight.advance_ratio=0.2) and runs with and without dynamic inflow (--set aero.inflow=dynamic).
description: Seed 001 soft-inplane blade (omega_v = 0.7), propulsive trim (cases.md §1)
rotor:
  blades: 3
  lock_number: 5.0
  solidity: 0.1
  lift_slope: 6.283185307179586   # 2 pi
  profile_drag: 0.01
  precone: 0.0
  hub_radius: 0.0
blade:
  structure: elastic
  lag_frequency: 0.7
  flap_frequency: 1.15
  torsion_frequency: 5.0
  coupling: 1.0
  chord: 0.07854
  mass_radius_of_gyration: 0.025
  inertia_ratio: 0.0
  tension_torsion: 1.5
  twist: 0.0
  modes: {flap: 2, lag: 2, torsion: 2}
flight:
  advance_ratio: 0.3
  trim: propulsive
  weight_coefficient: 0.07        # C_W / sigma
  flat_plate_area: 0.01           # f / (pi R^2)
aero:
  reversed_flow: false
  inflow: uniform
analysis:
  scheme: hodges_dowell
