"""wbmo.read_recording, lift windows and the robot against `wbmo mocap` and `wbmo model info`."""
import os
import unittest

import numpy as np

import wbmo
from wbmo_test_util import BAD_INPUTS, CMU115, ROBOT, TempDir, cli_error, cli_json

R1 = os.path.join(CMU115, "115_06.bvh")


class MocapTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.rec = wbmo.read_recording(R1)

    def test_recording_equals_cli(self):
        cli = cli_json("mocap", "info", R1)
        r = self.rec
        self.assertEqual(r.format, "bvh")
        self.assertEqual(r.skeleton, cli["skeleton"])
        self.assertEqual(r.skeleton, "cmu31")
        self.assertEqual(r.frame_rate, cli["frame_rate"])
        self.assertEqual(r.frames, cli["frames"])
        self.assertEqual(r.duration, cli["duration"])
        self.assertEqual(r.segments, cli["segment_names"])
        self.assertIsNone(r.com)  # BVH: no CoM in the file
        hips = r.positions["Hips"]
        self.assertEqual(hips.shape, (3, r.frames))
        self.assertFalse(hips.flags.writeable)
        np.testing.assert_array_equal(r.position("Hips"), hips)
        self.assertEqual(r.orientations["Hips"].shape, (4, r.frames))
        np.testing.assert_allclose(np.linalg.norm(r.orientations["Hips"], axis=0), 1.0, atol=1e-12)
        self.assertEqual(r.times[1], 1.0 / r.frame_rate)
        # Z up, metres: the pelvis of a standing adult is 0.8-1.1 m above the feet.
        feet = min(r.positions["LeftToeBase"][2, 0], r.positions["RightToeBase"][2, 0])
        self.assertTrue(0.8 < hips[2, 0] - feet < 1.1, hips[2, 0] - feet)
        np.testing.assert_array_equal(r.point("Hips"), hips)

    def test_lift_windows_equal_cli(self):
        cli = cli_json("mocap", "lifts", R1)["lifts"]
        py = wbmo.detect_lifts(self.rec)
        self.assertEqual(len(py), len(cli))
        for p, c in zip(py, cli):
            self.assertEqual((p.t0, p.t1, p.accepted, p.reason, p.picking_hand),
                             (c["t0"], c["t1"], c["accepted"], c["reason"], c["picking_hand"]))
        accepted = wbmo.lift_windows(self.rec, "auto")
        self.assertEqual(len(accepted), 1)
        w = accepted[0]
        self.assertTrue(w.accepted)
        self.assertAlmostEqual(w.t0, 0.83, places=2)   # manifest comment: 0.83-2.93 s
        self.assertAlmostEqual(w.t1, 2.93, places=2)
        self.assertEqual(wbmo.lift_windows(self.rec, f"auto@{w.lowest_time}")[0].t0, w.t0)
        d = wbmo.retarget(self.rec, ROBOT, window=w)
        self.assertEqual(d.window, (w.t0, w.t1))

    def test_missing_file(self):
        missing = os.path.join(CMU115, "missing.bvh")
        with self.assertRaises(wbmo.Error) as c:
            wbmo.read_recording(missing)
        self.assertIn(missing, str(c.exception))

    def test_malformed_bvh_equals_cli(self):
        for name in ("frame_line_short.bvh", "channel_count_7.bvh", "empty.bvh"):
            bad = os.path.join(BAD_INPUTS, "bvh", name)
            with self.assertRaises(wbmo.Error) as c:
                wbmo.read_recording(bad)
            self.assertEqual(str(c.exception), cli_error("mocap", "info", bad), name)
            self.assertIn(bad, str(c.exception))

    def test_window_errors(self):
        with self.assertRaises(wbmo.Error) as c:
            wbmo.lift_windows(self.rec, "5:1")
        self.assertIn("window", str(c.exception))
        with self.assertRaises(wbmo.Error) as c:
            wbmo.lift_windows(self.rec, "auto@0.1")
        self.assertEqual(str(c.exception),
                         cli_error("retarget", R1, "--robot", ROBOT, "--window", "auto@0.1"))

    def test_robot_equals_cli(self):
        cli = cli_json("model", "info", ROBOT)
        r = wbmo.Robot.load(ROBOT)
        self.assertEqual(r.name, cli["name"])
        self.assertEqual(r.mass, cli["mass"])
        self.assertAlmostEqual(r.mass, 33.06, places=2)
        self.assertEqual(len(r.joint_names), 28)
        self.assertEqual(r.home_qpos.shape, (r.nq,))
        self.assertIn("leg", r.chains)
        self.assertGreater(r.chain_length("leg"), 0.3)
        with TempDir() as d:
            with self.assertRaises(wbmo.Error) as c:
                wbmo.Robot.load(d)
            self.assertEqual(str(c.exception), cli_error("model", "info", d))


if __name__ == "__main__":
    unittest.main()
