# Hodges–Ormiston hypothetical blade in hover, precone 0.1 rad AND root torsion f = K_phi R/GJ = 5: curve D of
# seed 000 Fig. 6.4 (§6.6.4 "Influence of root torsion": lag instability 0 < theta < .305 at precone .1).
# omega_phi,NR = 1.908 is the nonrotating torsion frequency of the built-in blade (Table 4.1 footnote).
# Source: seed 000 (Giurgiutiu, "Vibrations and dynamic stability of rotor blades", Imperial College 1977),
# Table 4.1 "Configuration parameters for soft inplane rotor blades", column "Hypothetical blade, ref. [36,41]"
# (Hodges & Ormiston), and §4.4 "Selection of configuration parameters": nonrotating frequencies
# omega_v,NR = 0.576, omega_w,NR = 0.425, omega_phi,NR = 1.908 or 4.732 (rotating 0.700, 1.150, 2.5 or 5.0
# per rev); (k_A/k_m)^2 = 1.5; k_m/R = 0.025; k_m1/k_m2 = 0; c/R = pi/40; gamma = 5; sigma = 0.1 with four blades;
# a = 2 pi; precone range -0.05 ... 0.10 rad; pitch swept 0 ... 0.5 rad. The seed's OCR reads the drag as
# "Cd0/a = 0.01"; we use Cd0 = 0.01, the value of the cited literature (reference/cases.md §2).
# Uniform cantilever whose stiffness axes turn with the pitch: completely coupled, R = 1.
# Sweep the pitch with: --set flight.collective=0.3
description: Hodges–Ormiston hypothetical blade (seed 000 Table 4.1), precone 0.1 rad, root torsion f = 5, hover
rotor:
  blades: 4
  lock_number: 5.0
  solidity: 0.1
  lift_slope: 6.283185307179586   # 2 pi
  profile_drag: 0.01
  precone: 0.1                    # rad (seed 000 §6.6.3-6.6.4, Fig. 6.4)
  hub_radius: 0.0
blade:
  structure: elastic
  nonrotating_lag_frequency: 0.576
  nonrotating_flap_frequency: 0.425
  nonrotating_torsion_frequency: 1.908
  coupling: 1.0
  root_torsion_stiffness: 5.0    # f = K_phi R / GJ (seed 000 Fig. 6.6 "Root torsion, f = 5")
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
