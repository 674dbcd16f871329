# Bad model, inconsistent combination: a rigid blade with an elastic-blade stiffness key.
rotor:
  blades: 4
  lock_number: 5.0
  solidity: 0.1
  lift_slope: 6.2832
  profile_drag: 0.01
  precone: 0.0
blade:
  structure: rigid
  hinge_offset: 0.0
  flap_frequency: 1.15
  lag_frequency: 1.5
  torsion: rigid
  coupling: 1.0
  chord: 0.0785
  twist: 0.0
  flap_stiffness: 0.0081
flight:
  collective: 0.0
  advance_ratio: 0.0
