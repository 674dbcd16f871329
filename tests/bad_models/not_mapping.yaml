# Bad model: the top level is a list.
- rotor
- blade
