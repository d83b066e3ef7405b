"""wbmo.retarget and wbmo.ProMP against `wbmo retarget` and `wbmo promp fit/sample/condition`."""
import json
import os
import unittest

import numpy as np

import wbmo
from wbmo_test_util import CMU115, ROBOT, TempDir, cli_error, run_cli

CLIPS = {"r1": "115_06.bvh", "r2": "115_07.bvh", "s1": "115_01.bvh"}
TRAJECTORIES = ["waist_z", "com_x", "rhand_x", "rhand_z"]


def read_csv(path):
    """A wbmo CSV: (column names, rows x columns array); '#' lines are metadata."""
    with open(path) as f:
        lines = [l for l in f.read().splitlines() if not l.startswith("#")]
    names = lines[0].split(",")
    return names, np.array([[float(v) for v in l.split(",")] for l in lines[1:]])


def run(*args):
    rc, out, err = run_cli(*args)
    if rc != 0:
        raise AssertionError(f"wbmo {' '.join(args)} failed: {err}")
    return out


class PrompTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.robot = wbmo.Robot.load(ROBOT)
        cls.demos = [wbmo.retarget(wbmo.read_recording(os.path.join(CMU115, f)), cls.robot)
                     for f in CLIPS.values()]
        cls.tmp = TempDir()
        cls.dir = cls.tmp.__enter__()
        cls.csvs = []
        for demo, name in zip(cls.demos, CLIPS):
            path = os.path.join(cls.dir, name + ".csv")
            demo.save(path)
            cls.csvs.append(path)
        cls.cli_promp = os.path.join(cls.dir, "cli.json")
        run("promp", "fit", *cls.csvs, "--nbf", "5", "--trajectories", ",".join(TRAJECTORIES),
            "--out", cls.cli_promp)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.__exit__(None, None, None)

    def test_retarget_equals_cli(self):
        out = os.path.join(self.dir, "cli_r1.csv")
        run("retarget", os.path.join(CMU115, CLIPS["r1"]), "--robot", ROBOT, "--out", out)
        names, cli = read_csv(out)
        d = self.demos[0]
        self.assertEqual(names, d.columns)
        for i, name in enumerate(names):
            np.testing.assert_array_equal(d.column(name), cli[:, i], err_msg=name)
        # The arrays are the columns: robot_positions['waist'][2] is waist_z.
        np.testing.assert_array_equal(d.robot_positions["waist"][2], d.column("waist_z"))
        np.testing.assert_array_equal(d.human_positions["lhand"][0], d.column("human_lhand_x"))
        self.assertEqual(d.robot_positions["com"].shape, (3, 100))
        self.assertEqual(d.phase[0], 0.0)
        self.assertEqual(d.phase[-1], 1.0)
        # Eq. 10's ratio of the legs: robot / human leg length.
        self.assertAlmostEqual(d.ratios["leg"], d.robot_length["leg"] / d.human_length["leg"])
        self.assertLess(d.ratios["leg"], 1.0)  # the iCub is smaller than the person

    def test_fit_equals_cli(self):
        py = wbmo.ProMP.fit(self.demos, n_basis=5, trajectories=TRAJECTORIES)
        with open(self.cli_promp) as f:
            cli = json.load(f)
        self.assertEqual(json.loads(py.to_json()), cli)  # every number to the last bit
        from_csv = wbmo.ProMP.fit(self.csvs, n_basis=5, trajectories=TRAJECTORIES)
        np.testing.assert_array_equal(from_csv.mean_weights, py.mean_weights)
        self.assertEqual(py.names, TRAJECTORIES)
        self.assertEqual(py.num_weights, 20)
        self.assertEqual(py.num_demos, 3)

    def test_samples_equal_cli(self):
        out = os.path.join(self.dir, "samples.csv")
        run("promp", "sample", self.cli_promp, "--n", "4", "--seed", "7", "--points", "11",
            "--out", out)
        names, cli = read_csv(out)
        p = wbmo.ProMP.load(self.cli_promp)
        s = p.sample(4, rng=7, points=11)
        self.assertEqual(s.shape, (4, 11, 4))
        for k, name in enumerate(TRAJECTORIES):
            np.testing.assert_array_equal(s[:, :, k].ravel(), cli[:, names.index(name)],
                                          err_msg=name)
        # The same seed gives the same samples, another seed others; an Rng continues its stream.
        np.testing.assert_array_equal(p.sample(4, rng=wbmo.Rng(7), points=11), s)
        self.assertFalse(np.array_equal(p.sample(4, rng=8, points=11), s))
        rng = wbmo.Rng(7)
        first = p.sample_weights(1, rng)
        self.assertFalse(np.array_equal(p.sample_weights(1, rng), first))

    def test_mean(self):
        p = wbmo.ProMP.load(self.cli_promp)
        z = np.linspace(0, 1, 5)
        m = p.mean(z)
        self.assertEqual(m.shape, (5, 4))
        np.testing.assert_allclose(m, p.trajectory(z, p.mean_weights), rtol=0, atol=1e-15)
        np.testing.assert_array_equal(p.mean(0.5), m[2])
        # mu_w is the mean of the demonstrations' ridge weights (Section III-C): the mean of the
        # one-demonstration fits.
        single = [wbmo.ProMP.fit([d], trajectories=TRAJECTORIES).mean_weights for d in self.demos]
        np.testing.assert_allclose(np.mean(single, axis=0), p.mean_weights, rtol=1e-14, atol=0)
        # The mean follows the demonstrations' mean within 2.5 cm RMS (5 bases, 2 squats and a
        # stoop: the waist dips by more than 10 cm).
        phase = self.demos[0].phase
        average = np.mean([[d.column(n) for n in TRAJECTORIES] for d in self.demos], axis=0).T
        rms = np.sqrt(np.mean((p.mean(phase) - average) ** 2, axis=0))
        self.assertTrue(np.all(rms < 0.025), rms)
        waist = p.mean(phase)[:, 0]
        self.assertGreater(waist[0] - waist.min(), 0.10)
        self.assertEqual(p.variance(z).shape, (5, 4))
        self.assertTrue(np.all(p.variance(z) > 0))

    def test_condition_equals_cli(self):
        out = os.path.join(self.dir, "conditioned.json")
        spec = "z=0.5,waist_z=0.45,var=1e-6"
        run("promp", "condition", self.cli_promp, "--at", spec, "--out", out)
        with open(out) as f:
            cli = json.load(f)
        p = wbmo.ProMP.load(self.cli_promp)
        c = p.condition(spec)
        self.assertEqual(json.loads(c.to_json()), cli)
        self.assertEqual(json.loads(p.condition(wbmo.ViaPoint(0.5, "waist_z", 0.45)).to_json()),
                         cli)
        self.assertAlmostEqual(c.mean(0.5)[0], 0.45, places=4)

    def test_save_load_round_trip(self):
        p = wbmo.ProMP.fit(self.demos, trajectories=TRAJECTORIES)
        path = os.path.join(self.dir, "round_trip.json")
        p.save(path)
        q = wbmo.ProMP.load(path)
        np.testing.assert_array_equal(q.mean_weights, p.mean_weights)
        np.testing.assert_array_equal(q.weight_covariance, p.weight_covariance)

    def test_errors(self):
        with self.assertRaises(wbmo.Error) as c:
            wbmo.ProMP.fit(self.demos, trajectories=["waist_q"])
        self.assertIn("waist_q", str(c.exception))
        p = wbmo.ProMP.load(self.cli_promp)
        with self.assertRaises(wbmo.Error) as c:
            p.condition("z=0.5,nope=1")
        self.assertEqual(str(c.exception),
                         cli_error("promp", "condition", self.cli_promp, "--at", "z=0.5,nope=1",
                                   "--out", os.path.join(self.dir, "x.json")))
        bad = os.path.join(self.dir, "bad.json")
        with open(bad, "w") as f:
            f.write('{"format": "wbmo-promp", "version": 1,')
        with self.assertRaises(wbmo.Error) as c:
            wbmo.ProMP.load(bad)
        self.assertEqual(str(c.exception), cli_error("promp", "show", bad))


if __name__ == "__main__":
    unittest.main()
