"""wbmo.LiftBox against `wbmo rollout`: the same F and margins to the last bit, the same errors."""
import json
import os
import threading
import unittest

import numpy as np

import wbmo
from wbmo_test_util import CONFIG, ROBOT, TempDir, cli_error, cli_json


def perturbed_start(box):
    """The set's start moved a little inside the bounds (so the test is not the default run)."""
    x = box.start.copy()
    x[2] += 0.004   # waist_z[2]
    x[7] -= 0.003   # com_x[2]
    return x


class LiftBoxTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.box = wbmo.LiftBox(CONFIG, set="all")

    def test_description(self):
        b = self.box
        self.assertEqual(b.set, "all")
        self.assertEqual(b.dimension, 10)
        self.assertEqual(b.variable_names[0], "waist_z[0]")
        self.assertEqual(b.variable_names[9], "com_x[4]")
        np.testing.assert_array_equal(b.lower, [0.0] * 5 + [-0.5] * 5)
        np.testing.assert_array_equal(b.upper, [1.0] * 5 + [0.5] * 5)
        self.assertIn("grasp", b.margin_names)
        self.assertEqual(len(b.sets), 12)
        self.assertEqual(b.with_set("r1").set, "r1")
        self.assertEqual(b.robot.name, wbmo.Robot.load(ROBOT).name)
        # The start is the set's ProMP mean weights of waist_z and com_x.
        p = b.promp
        np.testing.assert_array_equal(b.x0[:5], p.weights("waist_z"))
        np.testing.assert_array_equal(b.x0[5:], p.weights("com_x"))

    def test_evaluate_equals_cli_bit_for_bit(self):
        x = perturbed_start(self.box)
        with TempDir() as d:
            w = os.path.join(d, "w.json")
            with open(w, "w") as f:
                json.dump(dict(zip(self.box.variable_names, x.tolist())), f)
            cli = cli_json("rollout", "--config", CONFIG, "--set", "all", "--weights", w)
            from_file = self.box.evaluate(w, log=False)
        py = self.box.evaluate(x)
        self.assertEqual(py["F"], cli["cost"])  # exact, not approximate
        self.assertEqual(py["feasible"], cli["feasible"])
        self.assertEqual(py["reason"], cli["reason"])
        self.assertEqual(py["outcome"], cli["outcome"])
        self.assertEqual(py["steps"], cli["steps"])
        self.assertEqual(py["grasp_step"], cli["grasp_step"])
        self.assertEqual(sorted(cli["margins"]), sorted(py["margin_names"]))
        for name, value in cli["margins"].items():
            self.assertEqual(py["margin"][name], value, name)
        np.testing.assert_array_equal(py["margins"], [cli["margins"][n] for n in py["margin_names"]])
        self.assertEqual(from_file["F"], py["F"])
        np.testing.assert_array_equal(from_file["margins"], py["margins"])
        # The perturbation changes F: the comparison is not of two default runs.
        self.assertNotEqual(py["F"], self.box.evaluate(None, log=False)["F"])

    def test_early_stop(self):
        # A feasible roll-out is the same bit for bit; a CoM leaning far forward ends as
        # 'stopped' (or falls first), sooner and with the same verdict as the whole roll-out.
        x = perturbed_start(self.box)
        whole = self.box.evaluate(x, log=False)
        cut = self.box.evaluate(x, log=False, early_stop=True)
        self.assertTrue(whole["feasible"])
        self.assertEqual(cut["F"], whole["F"])
        np.testing.assert_array_equal(cut["margins"], whole["margins"])
        outcomes = set()
        for lean in (0.02, 0.04, 0.06, 0.08, 0.1):
            y = x.copy()
            y[5:] += lean
            whole = self.box.evaluate(y, log=False)
            cut = self.box.evaluate(y, log=False, early_stop=True)
            self.assertEqual(cut["feasible"], whole["feasible"], lean)
            self.assertLessEqual(cut["steps"], whole["steps"], lean)
            outcomes.add(cut["outcome"])
        self.assertIn("stopped", outcomes)

    def test_log(self):
        e = self.box.evaluate(self.box.start)
        log = e["log"]
        n = e["steps"]
        self.assertEqual(e["outcome"], "completed")
        self.assertEqual(log["time"].shape, (n,))
        self.assertEqual(log["q"].shape, (n, len(log["joint_names"])))
        self.assertEqual(log["tau"].shape, log["q"].shape)
        self.assertEqual(log["com"].shape, (n, 3))
        self.assertEqual(log["reference"].shape, (n, len(log["channels"])))
        self.assertAlmostEqual(log["time"][1] - log["time"][0], log["control_period"])
        # A feasible roll-out lifts the box: it ends higher than it starts.
        self.assertTrue(e["feasible"])
        self.assertGreater(log["p_box"][-1, 2], log["p_box"][0, 2] + 0.1)
        # The waist follows its reference within 5 mm (README's table).
        k = log["channels"].index("Waist.z")
        self.assertLess(np.max(np.abs(log["reference"][:, k] - log["achieved"][:, k])), 0.005)

    def test_threads_give_the_same_results(self):
        xs = [self.box.start, perturbed_start(self.box)]
        sequential = [self.box.evaluate(x, log=False)["F"] for x in xs]
        parallel = [None, None]

        def run(i):
            parallel[i] = self.box.evaluate(xs[i], log=False)["F"]

        threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.assertEqual(parallel, sequential)

    def test_unknown_set(self):
        with self.assertRaises(wbmo.Error) as c:
            wbmo.LiftBox(CONFIG, set="r9")
        self.assertEqual(str(c.exception), cli_error("rollout", "--config", CONFIG, "--set", "r9"))
        self.assertIn("r_all", str(c.exception))  # lists the sets
        with self.assertRaises(wbmo.Error):
            self.box.with_set("nope")

    def test_missing_config(self):
        missing = os.path.join(os.path.dirname(CONFIG), "missing.yaml")
        with self.assertRaises(wbmo.Error) as c:
            wbmo.LiftBox(missing)
        self.assertEqual(str(c.exception), cli_error("rollout", "--config", missing))
        self.assertIn("missing.yaml", str(c.exception))

    def test_wrong_weight_count(self):
        with TempDir() as d:
            w = os.path.join(d, "w9.json")
            with open(w, "w") as f:
                json.dump([0.5] * 9, f)
            expected = cli_error("rollout", "--config", CONFIG, "--set", "all", "--weights", w)
            self.assertIn("expected an array of 10 numbers, got 9", expected)
            with self.assertRaises(wbmo.Error) as c:
                self.box.evaluate(w)
            self.assertEqual(str(c.exception), expected)
            with self.assertRaises(wbmo.Error) as c:
                self.box.read_weights(w)
            self.assertEqual(str(c.exception), expected)
            missing = os.path.join(d, "missing.json")
            with self.assertRaises(wbmo.Error) as c:
                self.box.evaluate(missing)
            self.assertEqual(str(c.exception),
                             cli_error("rollout", "--config", CONFIG, "--set", "all", "--weights",
                                       missing))
        with self.assertRaises(wbmo.Error) as c:
            self.box.evaluate(np.zeros(9))
        self.assertIn("expected an array of 10 numbers", str(c.exception))
        with self.assertRaises(wbmo.Error) as c:
            self.box.evaluate({"waist_z[0]": 0.5})
        self.assertIn("missing variable", str(c.exception))
        x = self.box.start.copy()
        x[3] = np.nan
        with self.assertRaises(wbmo.Error) as c:
            self.box.evaluate(x)
        self.assertIn("waist_z[3]", str(c.exception))
        self.assertTrue(issubclass(wbmo.Error, RuntimeError))

    def test_help_is_useful(self):
        doc = wbmo.LiftBox.__doc__
        for word in ("config", "set", "evaluate", "F", "margins", "feasible", "reason", "log",
                     "N m", "waist_z", "com_x"):
            self.assertIn(word, doc)


if __name__ == "__main__":
    unittest.main()
