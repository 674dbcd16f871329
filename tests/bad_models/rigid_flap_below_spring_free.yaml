# Bad model: rigid flap frequency below the zero-spring value.
rotor:
  blades: 4
  lock_number: 5.0
  solidity: 0.1
  lift_slope: 6.2832
  profile_drag: 0.01
  precone: 0.0
blade:
  structure: rigid
  hinge_offset: 0.1
  flap_frequency: 1.0
  lag_frequency: 0.7
  torsion: rigid
  coupling: 0.0
  chord: 0.0785
  twist: 0.0
flight:
  collective: 0.1
  advance_ratio: 0.0
