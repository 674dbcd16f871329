# Bad scheme: 'name' must equal the file stem (name_mismatch).
name: hodges_dowell
description: Copied from another scheme without renaming.
orders: {v: 1, w: 1, phi: 1, mu: 1/2}
truncation: {flap: 2, lag: 2, torsion: 3, axial: 1, hub: 2}
