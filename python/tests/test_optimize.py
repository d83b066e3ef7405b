"""wbmo.optimize against `wbmo optimize`: the same runs to the last bit, on the test problems,
on a problem written in Python and on a few roll-outs of the lift-box task."""
import unittest

import numpy as np

import wbmo
from wbmo_test_util import CONFIG, cli_error, cli_json


class PythonTr2:
    """The test problem 'tr2' written in Python: f = x1^2 + x2^2, g = 2 - x1 - x2 <= 0."""

    lower = [-10.0, -10.0]
    upper = [10.0, 10.0]
    constraint_names = ["sum_ge_2"]
    x0 = wbmo.TestProblem("tr2").x0

    def __init__(self):
        self.calls = 0

    def evaluate(self, x):
        self.calls += 1
        return x[0] * x[0] + x[1] * x[1], [2.0 - x[0] - x[1]]


class Failing(PythonTr2):
    def evaluate(self, x):
        raise ValueError("no roll-out today")


def same_run(test, py, cli):
    for key in ("status", "reason", "evaluations", "infeasible_evaluations", "F_initial",
                "F_star", "I", "best_weights", "best_margins", "feasible_end"):
        test.assertEqual(py[key], cli[key], key)


class OptimizeTest(unittest.TestCase):
    def test_test_problems_equal_cli(self):
        for problem, algorithm, budget in (("g06", "ccmaes", 300), ("g06", "cobyla", 200),
                                           ("tr2", "ags", 200), ("hb", "ccmaes", 300)):
            with self.subTest(problem=problem, algorithm=algorithm):
                cli = cli_json("optimize", "--problem", problem, "--algorithm", algorithm,
                               "--budget", str(budget), "--seed", "3", "--no-progress")
                py = wbmo.optimize(wbmo.TestProblem(problem), algorithm, budget, 3)
                same_run(self, py, cli)
                self.assertEqual(py["history"]["f"].shape, (py["evaluations"],))
                self.assertEqual(py["history"]["x"].shape, (py["evaluations"], len(py["x0"])))

    def test_converges_on_g06(self):
        p = wbmo.TestProblem("g06")
        r = wbmo.optimize(p, "ccmaes", budget=2000, seed=1)
        self.assertTrue(r["feasible_end"])
        self.assertAlmostEqual(r["F_star"], p.f_opt, delta=1e-3 * abs(p.f_opt))
        best = r["history"]["best_feasible_f"]
        self.assertTrue(np.all(np.diff(best[~np.isnan(best)]) <= 0))  # monotone

    def test_python_problem_equals_builtin(self):
        runs = {}
        for algorithm in ("cobyla", "ccmaes"):
            with self.subTest(algorithm=algorithm):
                py_problem = PythonTr2()
                py = wbmo.optimize(py_problem, algorithm, budget=80, seed=2)
                builtin = wbmo.optimize(wbmo.TestProblem("tr2"), algorithm, budget=80, seed=2)
                self.assertEqual(py["F_star"], builtin["F_star"])
                np.testing.assert_array_equal(py["best_x"], builtin["best_x"])
                np.testing.assert_array_equal(py["history"]["f"], builtin["history"]["f"])
                self.assertEqual(py_problem.calls, py["evaluations"])
                self.assertEqual(py["constraint_names"], ["sum_ge_2"])
                runs[algorithm] = py
        self.assertAlmostEqual(runs["cobyla"]["F_star"], 2.0, delta=1e-3)  # f* = 2 at (1, 1)

    def test_python_exception_propagates(self):
        with self.assertRaises(ValueError) as c:
            wbmo.optimize(Failing(), "cobyla", budget=10)
        self.assertIn("no roll-out today", str(c.exception))

    def test_errors(self):
        with self.assertRaises(wbmo.Error) as c:
            wbmo.optimize(wbmo.TestProblem("g06"), "nope", 10)
        self.assertEqual(str(c.exception),
                         cli_error("optimize", "--problem", "g06", "--algorithm", "nope",
                                   "--budget", "10"))
        with self.assertRaises(wbmo.Error) as c:
            wbmo.TestProblem("g99")
        self.assertEqual(str(c.exception),
                         cli_error("optimize", "--problem", "g99", "--algorithm", "cobyla"))
        with self.assertRaises(wbmo.Error):
            wbmo.optimize(wbmo.TestProblem("g06"), "cobyla", 10, x0=[1.0, 2.0, 3.0])

    def test_lift_box_equals_cli(self):
        box = wbmo.LiftBox(CONFIG, set="all")
        cli = cli_json("optimize", "--config", CONFIG, "--set", "all", "--algorithm", "cobyla",
                       "--budget", "4", "--seed", "1", "--no-progress")
        py = wbmo.optimize(box, "cobyla", budget=4, seed=1)
        same_run(self, py, cli)
        self.assertEqual(py["history"]["g"].shape, (4, len(box.margin_names)))
        np.testing.assert_array_equal(py["x0"], box.start)
        self.assertEqual(py["F_initial"], box.evaluate(box.start, log=False)["F"])


if __name__ == "__main__":
    unittest.main()
