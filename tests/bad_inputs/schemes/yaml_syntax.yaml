# Bad scheme, YAML syntax: an unclosed flow mapping.
name: yaml_syntax
description: bad input
orders: {v: 1, w: 1, phi: 1, mu: 1/2
truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}
