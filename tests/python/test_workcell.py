"""The Python module against the C++ library as the CLI uses it: the same summary as the CLI's
summary.json, overrides, errors naming file, line and key, kinematics (docs/python.md)."""
import json
import math
import os
import pathlib
import subprocess
import tempfile
import unittest

import workcell

SOURCE = pathlib.Path(os.environ["WORKCELL_SOURCE_DIR"])
CLI = os.environ["WORKCELL_CLI"]
SCENARIO = SOURCE / "scenarios" / "thesis-cell-100.toml"


def cli_json(*args, out_file=None):
    """What the CLI prints (JSON), or writes to out_file under a fresh directory."""
    with tempfile.TemporaryDirectory() as tmp:
        run = subprocess.run([CLI, *args, *(["--out", tmp + "/out"] if out_file else [])],
                             capture_output=True, text=True, check=False)
        if out_file:
            return run.returncode, json.loads(pathlib.Path(tmp, "out", out_file).read_text())
        return run.returncode, json.loads(run.stdout)


class Simulate(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.result = workcell.simulate(workcell.load_scenario(SCENARIO))

    def test_summary_is_the_clis_summary_json(self):
        status, summary = cli_json("simulate", "--quiet", str(SCENARIO), out_file="summary.json")
        self.assertEqual(status, 0)
        self.assertEqual(self.result.summary, summary)
        self.assertEqual(list(self.result.summary), list(summary))  # the same keys in the same order

    def test_trace_columns_match_the_summary(self):
        trace = self.result.trace
        time = trace["time_s"]
        self.assertEqual(len(time), len(trace["phase"]))
        self.assertIn("synchronise", trace["phase"])
        try:
            import numpy
            self.assertIsInstance(time, numpy.ndarray)
        except ImportError:
            self.assertIsInstance(time, list)
        # The sync error's statistics over the synchronised rows from from_time_s, as the summary gives them.
        stats = self.result.summary["sync_error_mm"]
        errors = [e for t, p, e in zip(time, trace["phase"], trace["sync_error_x_mm"])
                  if p == "synchronise" and t >= stats["from_time_s"] - 1e-9]
        self.assertEqual(len(errors), stats["samples"])
        self.assertAlmostEqual(math.sqrt(sum(e * e for e in errors) / len(errors)), stats["rms"], delta=1e-5)
        self.assertAlmostEqual(max(map(abs, errors)), stats["max"], delta=1e-5)

    def test_scenario_names_the_files_it_read(self):
        names = sorted(pathlib.Path(p).name for p in self.result.scenario.inputs)
        self.assertEqual(names, ["puma560-thesis.toml", "puma560.toml"])


class Overrides(unittest.TestCase):
    def test_an_override_changes_the_result_as_the_clis_does(self):
        override = "conveyor.speed_mm_s=150"
        run = workcell.simulate(workcell.load_scenario(str(SCENARIO), [override]))
        plain = workcell.simulate(workcell.load_scenario(SCENARIO))
        self.assertNotEqual(run.summary["interception"], plain.summary["interception"])
        _, summary = cli_json("simulate", "--quiet", str(SCENARIO), "--set", override, out_file="summary.json")
        self.assertEqual(run.summary, summary)

    def test_a_bad_key_raises_with_file_line_and_key(self):
        text = SCENARIO.read_text().replace("speed_mm_s = 100.0", "speed_mm_s = -5.0", 1)
        lines = text.splitlines()
        line = next(i for i, l in enumerate(lines, 1) if l.startswith("speed_mm_s = -5.0"))
        with tempfile.TemporaryDirectory() as tmp:
            bad = pathlib.Path(tmp, "bad.toml")
            bad.write_text(text)
            with self.assertRaises(workcell.InputError) as caught:
                workcell.load_scenario(bad)
        message = str(caught.exception)
        self.assertIn(f"{bad}:{line}: conveyor.speed_mm_s:", message)
        self.assertIsInstance(caught.exception, ValueError)

    def test_an_unknown_override_names_the_key(self):
        with self.assertRaises(workcell.InputError) as caught:
            workcell.load_scenario(SCENARIO, ["conveyor.speed_mm_z=3"])
        self.assertIn("conveyor.speed_mm_z", str(caught.exception))


class Robot(unittest.TestCase):
    Q_DEG = [10, 45, 170, 20, 35, -15]

    def test_fk_is_the_clis(self):
        _, expected = cli_json("robot", "fk", "--model", "puma560", "--q-deg", ",".join(map(str, self.Q_DEG)))
        self.assertEqual(workcell.fk("puma560", self.Q_DEG), expected)

    def test_rne_is_the_clis(self):
        qd, qdd = [0.5, -0.2, 0.3, 0, 0.1, 0], [1, 0.5, -1, 0, 0, 0.2]
        _, expected = cli_json("robot", "rne", "--model", "puma560", "--q-deg", ",".join(map(str, self.Q_DEG)),
                               "--qd-rad-s", ",".join(map(str, qd)), "--qdd-rad-s2", ",".join(map(str, qdd)),
                               "--payload-kg", "2")
        self.assertEqual(workcell.rne("puma560", self.Q_DEG, qd, qdd, payload_kg=2), expected)
        self.assertNotEqual(workcell.rne("puma560", self.Q_DEG, qd, qdd), expected)  # the payload counts

    def test_jacobian_is_the_derivative_of_fk(self):
        jacobian = workcell.jacobian("puma560", self.Q_DEG)
        step = 1e-6  # rad
        for joint in range(6):
            moved = list(self.Q_DEG)
            moved[joint] += math.degrees(step)
            a = workcell.fk("puma560", self.Q_DEG)["position_mm"]
            b = workcell.fk("puma560", moved)["position_mm"]
            for axis in range(3):  # mm per rad against m/s per rad/s
                self.assertAlmostEqual((b[axis] - a[axis]) / step * 1e-3, jacobian[axis][joint], delta=1e-5)

    def test_inertia_is_what_rne_needs_to_accelerate(self):
        qdd = [1, 0.5, -1, 0.3, 0, 0.2]
        for payload in (0.0, 2.0):
            m = workcell.inertia("puma560", self.Q_DEG, payload_kg=payload)
            at_rest = dict(gravity_m_s2=0.0, payload_kg=payload, friction=False)
            tau = workcell.rne("puma560", self.Q_DEG, [0] * 6, qdd, **at_rest)["torque_nm"]
            for row in range(6):
                self.assertAlmostEqual(sum(m[row][c] * qdd[c] for c in range(6)), tau[row], delta=1e-9)
                for column in range(6):
                    self.assertAlmostEqual(m[row][column], m[column][row], delta=1e-12)
        self.assertNotAlmostEqual(workcell.inertia("puma560", self.Q_DEG, motor_inertia=False)[0][0],
                                  workcell.inertia("puma560", self.Q_DEG)[0][0])

    def test_fk_ik_round_trip(self):
        pose = workcell.fk("puma560", self.Q_DEG)
        r = pose["rotation"]
        # Roll, pitch, yaw about the fixed x, y, z axes: R = Rz(yaw) Ry(pitch) Rx(roll).
        rpy = [math.degrees(math.atan2(r[2][1], r[2][2])), math.degrees(math.asin(-r[2][0])),
               math.degrees(math.atan2(r[1][0], r[0][0]))]
        answer = workcell.ik("puma560", pose["position_mm"], rpy)
        self.assertEqual(len(answer["solutions"]), 8)
        best = min(answer["solutions"], key=lambda s: max(abs(math.remainder(a - b, 360))
                                                          for a, b in zip(s["q_deg"], self.Q_DEG)))
        for a, b in zip(best["q_deg"], self.Q_DEG):
            self.assertAlmostEqual(math.remainder(a - b, 360), 0, delta=1e-6)
        _, expected = cli_json("robot", "ik", "--model", "puma560", "--position-mm",
                               ",".join(repr(x) for x in pose["position_mm"]), "--rpy-deg",
                               ",".join(repr(x) for x in rpy))
        self.assertEqual(len(expected["solutions"]), 8)

    def test_an_unreachable_pose_has_no_solution(self):
        answer = workcell.ik("puma560", [5000, 0, 0], [0, 0, 0])
        self.assertEqual(answer["solutions"], [])
        self.assertIn("failure", answer)


class DesignAndVision(unittest.TestCase):
    def test_design_is_the_clis(self):
        cell = SOURCE / "cells" / "thesis-cell.toml"
        _, expected = cli_json("design", "--json", str(cell))
        self.assertEqual(workcell.design(cell), expected)

    def test_analysis_of_a_rendered_part_as_file_and_array(self):
        with tempfile.TemporaryDirectory() as tmp:
            image = pathlib.Path(tmp, "part.pgm")
            render = subprocess.run([CLI, "vision", "render", "l-bracket", "--x-mm", "-30", "--y-mm", "20",
                                     "--theta-deg", "30", "--out", str(image)], capture_output=True, text=True,
                                    check=True)
            mm_per_px = json.loads(render.stdout)["mm_per_px"]
            run = subprocess.run([CLI, "vision", "analyze", str(image), "--mm-per-px", ",".join(map(repr, mm_per_px))],
                                 capture_output=True, text=True, check=True)
            expected = json.loads(run.stdout)
            found = workcell.analyze_image(image, mm_per_px)
            pgm = image.read_bytes()
        self.assertEqual(found["parts"], expected["parts"])
        self.assertEqual(found["size_px"], expected["size_px"])
        self.assertEqual(found["parts"][0]["identity"], "l-bracket")
        self.assertAlmostEqual(found["parts"][0]["theta_deg"], 30, delta=3)
        try:
            import numpy
        except ImportError:
            return
        # The same image as an array of grey levels (P5: magic, width, height, maxval, then the pixels).
        magic, width, height, maxval, pixels = pgm.split(maxsplit=4)
        self.assertEqual((magic, maxval), (b"P5", b"255"))
        grey = numpy.frombuffer(pixels, dtype=numpy.uint8).reshape(int(height), int(width))
        self.assertEqual(workcell.analyze_image(grey, mm_per_px)["parts"], expected["parts"])

    def test_a_bad_pixel_size_is_refused(self):
        with self.assertRaises(ValueError) as caught:
            workcell.analyze_image([[0]], [0, 1])
        self.assertIn("mm_per_px", str(caught.exception))


if __name__ == "__main__":
    unittest.main()
