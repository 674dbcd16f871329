#!/usr/bin/env python3
"""Example (docs/python.md): the rigid flap-lag blade in hover at a few collectives from Python: the equilibrium,
the eigenvalues with their labels, and the eigenvectors as numpy arrays; the same model from a dict.

    PYTHONPATH=build/python /usr/bin/python3 examples/hover_modes.py      (from the repository root)
"""
import numpy as np

import rotor

MODEL = "models/blades/rigid_flap_lag.yaml"

print(f"{'collective':>10} {'C_T':>12}  mode         real         imag   damping")
for theta in (0.0, 0.1, 0.2):
    h = rotor.hover(rotor.load(MODEL, [f"flight.collective={theta}"]))
    ct = h["equilibrium"]["thrust_coefficient"]
    for m in h["modes"]:
        print(f"{theta:10.2f} {ct:12.6f}  {m['label']:<8} {m['real']:12.6f} {m['imag']:12.6f} {m['damping_ratio']:9.6f}")
    v = h["arrays"]["eigenvectors"]  # column k: mode k over the coordinates h["arrays"]["coordinates"]
    assert v.shape == (2, len(h["modes"])) and np.all(np.isfinite(v))

# A model as a dict: the keys of a model file, checked the same way (errors raise rotor.ModelError)
blade = {"structure": "rigid", "hinge_offset": 0.0, "flap_frequency": 1.15, "lag_frequency": 1.5, "torsion": "rigid",
         "coupling": 1.0, "chord": 0.0785398, "twist": 0.0}
model = {"rotor": {"blades": 4, "lock_number": 5.0, "solidity": 0.1, "lift_slope": 6.283185307179586,
                   "profile_drag": 0.01, "precone": 0.0},
         "blade": blade, "flight": {"collective": 0.2, "advance_ratio": 0.0},
         "aero": {"reversed_flow": False, "inflow": "uniform"}, "analysis": {"scheme": "hodges_dowell"}}
print("from a dict:", [(m["label"], round(m["damping_ratio"], 6)) for m in rotor.hover(rotor.load(model))["modes"]])
try:
    rotor.load(model, ["blade.lag_frequency=-1"])
except rotor.ModelError as e:
    print("model error:", e)
