# Bad scheme: the flow list of the rule is never closed.
name: malformed
description: Not valid YAML.
orders: {v: 1, w: 1, phi: 1, mu: 1/2}
truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}
rules:
  - action: drop
    equations: [lag, torsion
    why: "unterminated"
