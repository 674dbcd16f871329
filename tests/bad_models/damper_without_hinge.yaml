# Bad model: a lag damper on a rigid blade whose lag hinge is switched off.
rotor:
  blades: 4
  lock_number: 5.0
  solidity: 0.1
  lift_slope: 6.2832
  profile_drag: 0.01
  precone: 0.0
blade:
  structure: rigid
  hinge_offset: 0.04
  flap_spring: 0.0
  lag_spring: 0.01
  lag_damper: 0.02
  modes: {flap: 1, lag: 0, torsion: 0}
  torsion: rigid
  chord: 0.0785
  twist: 0.0
flight:
  collective: 0.1
  advance_ratio: 0.0
