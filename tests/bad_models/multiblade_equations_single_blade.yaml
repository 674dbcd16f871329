# Bad model: the generated multiblade equations asked for in the single-blade frame.
rotor:
  blades: 4
  lock_number: 5.0
  solidity: 0.1
  lift_slope: 6.2832
  profile_drag: 0.01
  precone: 0.0
  hub_radius: 0.0
blade:
  structure: elastic
  lag_frequency: 0.7
  flap_frequency: 1.15
  torsion_frequency: 5.0
  coupling: 1.0
  chord: 0.0785
  mass_radius_of_gyration: 0.025
  inertia_ratio: 0.0
  tension_torsion: 1.5
  twist: 0.0
  modes: {flap: 2, lag: 2, torsion: 1}
flight:
  collective: 0.1
  advance_ratio: 0.0
analysis:
  multiblade_equations: generated
