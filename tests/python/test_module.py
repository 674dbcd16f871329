"""The Python module against the CLI (docs/python.md): every analysis the module exposes gives the JSON document
`rotor ... --json` prints for the same model and overrides (the rigid flap-lag blade: 2 coordinates, cheap), a model
error raised in Python carries the CLI's one line, and the numpy arrays agree with a second method (the hover
eigenvalues from numpy's eigenvalues of the sampled M, C, K; the eigenvectors in the hover equations).

Run by ctest (python.module) with the interpreter the module was built for; ROTOR_EXE names the CLI."""
import json
import os
import subprocess
import tempfile
import unittest

import numpy as np

import rotor

EXE = os.environ["ROTOR_EXE"]
RIGID = "models/blades/rigid_flap_lag.yaml"
FORWARD = ["flight.collective=0.15", "flight.advance_ratio=0.2", "flight.shaft_angle=0"]


def cli(*args):
    """`rotor ARGS`: (exit code, stdout parsed as JSON or None, stderr)."""
    r = subprocess.run([EXE, *args], capture_output=True, text=True)
    return r.returncode, (json.loads(r.stdout) if r.stdout.strip() else None), r.stderr


def sets(overrides):
    return [a for o in overrides for a in ("--set", o)]


def without_arrays(d):
    d = dict(d)
    d.pop("arrays", None)
    return d


class ModuleEqualsCli(unittest.TestCase):
    def check(self, command, result, overrides, *extra):
        code, doc, err = cli(command, RIGID, *sets(overrides), *extra, "--json")
        self.assertEqual(code, 0, err)
        self.assertEqual(without_arrays(result), doc, command)

    def test_single_model_analyses(self):
        hover_set = ["flight.collective=0.2"]
        self.check("modes", rotor.modes(rotor.load(RIGID)), [])
        self.check("hover", rotor.hover(rotor.load(RIGID, hover_set)), hover_set)
        m = rotor.load(RIGID, FORWARD)
        self.check("trim", rotor.trim(m), FORWARD)
        fl = rotor.floquet(m)
        self.check("floquet", fl, FORWARD)
        self.assertEqual([e["label"] for e in fl["exponents"]], ["flap 1", "lag 1"])
        self.check("floquet", rotor.multiblade(m), FORWARD + ["analysis.frame=multiblade"])
        self.check("loads", rotor.loads(m, stations=[0.5]), FORWARD, "--stations", "0.5")

    def test_sweep_is_the_cli_sweep(self):
        over = "flight.collective=0:0.2:0.1"
        points = rotor.sweep(rotor.load(RIGID), over, threads=1)
        code, doc, err = cli("sweep", RIGID, "--over", over, "--threads", "1", "--json")
        self.assertEqual(code, 0, err)
        self.assertEqual(points, doc["points"])
        self.assertEqual([p["value"] for p in points], [0, 0.1, 0.2])

    def test_sweep_errors_carry_the_cli_line(self):
        # a point's value the model refuses (a negative lag frequency) and a usage error (one point)
        for over, kind, exit_code in (("blade.lag_frequency=-1:1:1", rotor.ModelError, 3),
                                      ("flight.collective=0:0:0.1", ValueError, 2)):
            code, _, err = cli("sweep", RIGID, "--over", over, "--threads", "1", "--json")
            self.assertEqual(code, exit_code, err)
            with self.assertRaises(kind) as e:
                rotor.sweep(rotor.load(RIGID), over, threads=1)
            self.assertEqual(str(e.exception), err.strip().splitlines()[-1])

    def test_model_errors_carry_the_cli_line(self):
        bad = "tests/bad_models/negative_frequency.yaml"
        code, _, err = cli("hover", bad)
        self.assertEqual(code, 3)
        with self.assertRaises(rotor.ModelError) as e:
            rotor.load(bad)
        self.assertEqual(str(e.exception) + "\n", err)
        # an override's error, and an analysis's own model error (hover with advance_ratio > 0)
        code, _, err = cli("hover", RIGID, "--set", "blade.lag_frequency=abc")
        with self.assertRaises(rotor.ModelError) as e:
            rotor.load(RIGID, ["blade.lag_frequency=abc"])
        self.assertEqual((code, str(e.exception) + "\n"), (3, err))
        code, _, err = cli("hover", RIGID, *sets(FORWARD))
        with self.assertRaises(rotor.ModelError) as e:
            rotor.hover(rotor.load(RIGID, FORWARD))
        self.assertEqual((code, str(e.exception) + "\n"), (3, err))
        # a dict: the same validation and the CLI's line for the same text in a file (the dict's text is its
        # indented JSON, which is YAML), named <dict>
        d = {"rotor": {"blades": 4, "lock_number": 5.0, "solidity": 0.1, "lift_slope": 6.283185307179586,
                       "profile_drag": 0.01, "precone": 0.0},
             "blade": {"structure": "rigid", "hinge_offset": 0.0, "flap_frequency": -1, "lag_frequency": 1.5,
                       "torsion": "rigid", "coupling": 1.0, "chord": 0.07853981633974483, "twist": 0.0},
             "flight": {"collective": 0.0, "advance_ratio": 0.0},
             "aero": {"reversed_flow": False, "inflow": "uniform"}, "analysis": {"scheme": "hodges_dowell"}}
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "dict.yaml")
            with open(path, "w") as f:
                f.write(json.dumps(d, indent=2) + "\n")
            code, _, err = cli("hover", path)
        self.assertEqual(code, 3)
        with self.assertRaises(rotor.ModelError) as e:
            rotor.load(d)
        self.assertEqual(str(e.exception) + "\n", err.replace(path, "<dict>"))
        self.assertRegex(str(e.exception), r"^<dict>:[0-9]+: key 'blade.flap_frequency': ")
        # a dict model with valid values is the file's model
        d["blade"]["flap_frequency"] = 1.15
        self.assertEqual(without_arrays(rotor.hover(rotor.load(d, ["flight.collective=0.2"]))),
                         without_arrays(rotor.hover(rotor.load(RIGID, ["flight.collective=0.2"]))))
        # no convergence: ConvergenceError with the CLI's line
        code, _, err = cli("hover", RIGID, "--set", "flight.collective=0.2", "--max-newton", "1")
        with self.assertRaises(rotor.ConvergenceError) as e:
            rotor.hover(rotor.load(RIGID, ["flight.collective=0.2"]), max_newton=1)
        self.assertEqual((code, str(e.exception) + "\n"), (1, err))

    def test_arrays_against_a_second_method(self):
        # In hover (advance ratio 0) the periodic M, C, K of the trim are constant in psi, and the eigenvalues of
        # their first-order matrix are rotor.hover's exponents (numpy's eig against the runtime's eigen-analysis).
        hover_set = ["flight.collective=0.2"]
        h = rotor.hover(rotor.load(RIGID, hover_set))
        t = rotor.trim(rotor.load(RIGID, hover_set), samples=8)
        a = t["arrays"]
        self.assertEqual(a["M"].shape, (8, 2, 2))
        for k in ("M", "C", "K"):
            self.assertLess(np.abs(a[k] - a[k][0]).max(), 1e-12 * max(1.0, np.abs(a[k]).max()), k)
        M, C, K = a["M"][0], a["C"][0], a["K"][0]
        n = M.shape[0]
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
        s = np.linalg.eigvals(A)
        s = np.sort_complex(s[s.imag >= 0])
        ours = np.sort_complex(h["arrays"]["exponents"])
        np.testing.assert_allclose(s, ours, rtol=0, atol=1e-9)
        for m, e in zip(h["modes"], h["arrays"]["exponents"]):
            self.assertAlmostEqual(complex(m["real"], m["imag"]), e, delta=1e-15)
        # each eigenvector solves (s^2 M + s C + K) v = 0
        for k, e in enumerate(h["arrays"]["exponents"]):
            v = h["arrays"]["eigenvectors"][:, k]
            r = (e * e * M + e * C + K) @ v
            self.assertLess(np.linalg.norm(r), 1e-9 * np.linalg.norm(v) * max(1.0, abs(e) ** 2), k)
        self.assertEqual(h["arrays"]["coordinates"], ["lag 1", "flap 1"])


if __name__ == "__main__":
    unittest.main()
