"""The Python reader (python/sweep_results) on a database made by the built `sweep`: a tiny
hysteresis study with three seeds and frames, read as tables with units, its final states
and frames decoded from their blobs and compared with `sweep export --format csv`, the
standard errors over seeds compared with a computation of this test's own, the example
script run (figures with matplotlib), and a checkpoint of a run stopped by SIGINT decoded.

    SWEEP_BINARY=build/sweep SWEEP_SOURCE_DIR=. PYTHONPATH=python python3 test_sweep_results.py
Exits 77 (skipped) without numpy."""

import csv
import math
import os
import signal
import sqlite3
import statistics
import subprocess
import sys
import tempfile
import time
import unittest

try:
    import numpy as np
except ImportError:
    print("numpy is not installed (apt-get install python3-numpy): skipped")
    sys.exit(77)

import sweep_results as sr

SWEEP = os.environ["SWEEP_BINARY"]
SOURCE = os.environ["SWEEP_SOURCE_DIR"]
STUDY = os.path.join(SOURCE, "tests", "results", "tiny-hysteresis.json")
SEEDS = (1, 2, 3)

try:
    import pandas  # noqa: F401
    HAVE_PANDAS = True
except ImportError:
    HAVE_PANDAS = False
try:
    import matplotlib  # noqa: F401
    HAVE_MATPLOTLIB = True
except ImportError:
    HAVE_MATPLOTLIB = False


def sweep(*args, **kwargs):
    return subprocess.run([SWEEP, *args], capture_output=True, text=True, **kwargs)


class Reader(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.scratch = tempfile.TemporaryDirectory()
        cls.dir = cls.scratch.name
        cls.db_path = os.path.join(cls.dir, "seeds.db")
        done = sweep("run", STUDY, "--db", cls.db_path, "--jobs", "2",
                     "--set", "seeds=[1, 2, 3]", "--set", "R_over_d=[4]",
                     "--set", "run.frame_interval=1")
        if done.returncode != 0:
            raise RuntimeError(f"sweep run exited {done.returncode}: {done.stderr}")
        cls.db = sr.open(cls.db_path)
        cls.run_id = cls.db.connection.execute(
            "SELECT run_id FROM runs WHERE status = 'done' ORDER BY Cv, seed LIMIT 1").fetchone()[0]

    @classmethod
    def tearDownClass(cls):
        cls.db.close()
        cls.scratch.cleanup()

    def test_tables_views_and_their_units(self):
        names = self.db.tables()
        for name in ("runs", "results", "samples", "final_states", "frames", "units",
                     "hysteresis", "critical_points"):
            self.assertIn(name, names)
        self.assertEqual(self.db.units("runs")["Cv"], "Pa s")
        self.assertEqual(self.db.units("runs")["R_over_d"], "d")
        self.assertEqual(self.db.units("results")["Vavg"], "U")
        self.assertEqual(self.db.units("samples")["t_s"], "s")
        self.assertEqual(self.db.units("msd")["msd_m2"], "m^2")
        self.assertEqual(self.db.units("histograms")["density"], "1/U")
        self.assertEqual(self.db.units("critical_points")["forward_Cv_below"], "Pa s")
        # Every column of every table and view has a declared unit.
        undeclared = [(t, c) for t, columns in self.db.units().items()
                      for c, unit in columns.items() if unit is None]
        self.assertEqual(undeclared, [])
        for table in names:
            columns = [r[1] for r in self.db.connection.execute(
                f'SELECT * FROM pragma_table_info("{table}")')]
            self.assertEqual(sorted(self.db.units(table)), sorted(columns), table)
        described = dict((c, (u, d)) for c, u, d in self.db.describe("results"))
        self.assertIn("measurement window", described["Vavg"][1])

    def test_tables_are_dataframes_or_structured_arrays(self):
        plain = sr.open(self.db_path, use_pandas=False)
        runs = plain.table("runs")
        self.assertIsInstance(runs, np.ndarray)
        self.assertEqual(len(runs), len(set(runs["run_id"])))
        self.assertEqual(runs["Cv"].dtype, np.float64)
        self.assertEqual(sorted(set(runs["seed"].tolist())), list(SEEDS))
        if HAVE_PANDAS:
            frame = self.db.table("runs")
            self.assertEqual(list(frame.columns), list(runs.dtype.names))
            self.assertEqual(sorted(frame["run_id"]), sorted(runs["run_id"]))
            self.assertEqual(frame.attrs["units"]["Cv"], "Pa s")
            samples = self.db.samples
            self.assertGreater(len(samples), 0)
        plain.close()

    def test_a_final_state_is_what_export_csv_writes(self):
        out = os.path.join(self.dir, "final.csv")
        done = sweep("export", self.run_id, "--format", "csv", "--out", out,
                     "--db", self.db_path)
        self.assertEqual(done.returncode, 0, done.stderr)
        with open(out) as f:
            rows = list(csv.DictReader(f))
        state = self.db.final_state(self.run_id[:8])
        self.assertEqual(state.n, len(rows))
        self.assertEqual(state.n_agents, sum(r["kind"] == "agent" for r in rows))
        self.assertEqual(list(state.kinds()), [r["kind"] for r in rows])
        # 17 significant digits: the same doubles, bit for bit.
        for k, row in enumerate(rows):
            self.assertEqual((state.r[k, 0], state.r[k, 1]), (float(row["x"]), float(row["y"])))
            self.assertEqual((state.v[k, 0], state.v[k, 1]), (float(row["vx"]), float(row["vy"])))
        stored = self.db.connection.execute(
            "SELECT n_agents, n_walls, sim_time_s FROM final_states WHERE run_id = ?",
            (self.run_id,)).fetchone()
        self.assertEqual((state.n_agents, state.n_walls, state.time), stored)

    def test_frames_decode_and_the_last_is_the_final_state(self):
        frames = self.db.frames(self.run_id)
        self.assertEqual([k for k, _ in frames], list(range(5)))
        self.assertEqual(frames[0][1].step, 0)
        final = self.db.final_state(self.run_id)
        self.assertTrue(np.array_equal(frames[-1][1].r, final.r))
        self.assertTrue(np.array_equal(frames[-1][1].v, final.v))

    def test_a_damaged_blob_is_refused(self):
        blob = bytearray(self.db.connection.execute(
            "SELECT state FROM final_states WHERE run_id = ?", (self.run_id,)).fetchone()[0])
        self.assertTrue(sr.is_sealed(blob))
        sr.decode_state(bytes(blob))
        blob[100] ^= 1
        with self.assertRaisesRegex(sr.BlobError, "checksum"):
            sr.decode_state(bytes(blob))
        with self.assertRaisesRegex(sr.BlobError, "seal says"):
            sr.decode_state(bytes(blob[:-1]))

    def independent_loop(self):
        """Per (R/d, direction, Cv): mean and standard error of Vavg over the seeds, from
        plain SQL and the statistics module."""
        groups = {}
        connection = sqlite3.connect(self.db_path)
        for rd, direction, cv, seed, vavg in connection.execute(
                "SELECT R_over_d, direction, Cv, seed, Vavg FROM hysteresis "
                "WHERE study = 'tiny-hysteresis'"):
            groups.setdefault((rd, direction, cv), {})[seed] = vavg
        connection.close()
        return {key: (statistics.fmean(v.values()),
                      statistics.stdev(v.values()) / math.sqrt(len(v)), len(v))
                for key, v in groups.items()}

    def test_the_standard_error_over_seeds(self):
        expected = self.independent_loop()
        self.assertEqual({n for _, _, n in expected.values()}, {len(SEEDS)})
        for use_pandas in (False, True) if HAVE_PANDAS else (False,):
            loop = sr.open(self.db_path, use_pandas=use_pandas).table(
                "hysteresis", "study = ?", ("tiny-hysteresis",))
            stats = sr.seed_statistics(loop, ["R_over_d", "direction", "Cv"], "Vavg")
            self.assertEqual(len(stats["mean"]), len(expected))
            for k in range(len(stats["mean"])):
                key = (stats["R_over_d"][k], stats["direction"][k], stats["Cv"][k])
                mean, se, n = expected[key]
                self.assertEqual(stats["n"][k], n)
                self.assertEqual(tuple(stats["seeds"][k]), SEEDS)
                self.assertAlmostEqual(stats["mean"][k], mean, delta=1e-14)
                self.assertAlmostEqual(stats["se"][k], se, delta=1e-14 + 1e-12 * se)
                self.assertGreater(stats["se"][k], 0)

    def test_the_example_draws_the_loop_and_g_of_r(self):
        out = os.path.join(self.dir, "example")
        done = subprocess.run(
            [sys.executable, os.path.join(SOURCE, "examples", "hysteresis_analysis.py"),
             "--db", self.db_path, "--study", "tiny-hysteresis", "--out", out, "--bins", "20"],
            capture_output=True, text=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        with open(os.path.join(out, "hysteresis_seeds.csv")) as f:
            rows = list(csv.DictReader(f))
        expected = self.independent_loop()
        self.assertEqual(len(rows), len(expected))
        for row in rows:
            mean, se, n = expected[(float(row["R_over_d"]), row["direction"], float(row["Cv"]))]
            self.assertAlmostEqual(float(row["Vavg_se"]), se, delta=1e-14 + 1e-12 * se)
            self.assertEqual(int(row["seeds"]), n)
        with open(os.path.join(out, "g_r.csv")) as f:
            g = [float(r["g"]) for r in csv.DictReader(f)]
        self.assertEqual(len(g), 20)
        self.assertEqual(g[0], 0.0)  # soft disks: no pair much closer than d
        if HAVE_MATPLOTLIB:
            for name in ("hysteresis_seeds.png", "g_r.png"):
                path = os.path.join(out, name)
                self.assertTrue(os.path.exists(path), path)
                with open(path, "rb") as f:
                    self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        else:
            print("matplotlib is not installed: the example's figures were not checked")


class Analysis(unittest.TestCase):
    def test_g_of_r_of_uniform_points_is_one(self):
        rng = np.random.default_rng(7)
        radius = 1.0
        points = rng.uniform(-1, 1, size=(6000, 2))
        points = points[np.hypot(points[:, 0], points[:, 1]) < radius][:2000]
        state = sr.State(len(points), 0, 0.0, points, np.zeros_like(points),
                         np.zeros_like(points), np.zeros((0, 2)), np.zeros((0, 2)))
        _, g = sr.radial_distribution(state, bins=10, r_max=1.5, radius=radius)
        self.assertTrue(np.all(np.abs(g - 1) < 0.05), g)

    def test_one_seed_has_no_standard_error(self):
        stats = sr.seed_statistics({"Cv": [1.0, 1.0, 2.0], "seed": [1, 2, 1],
                                    "Vavg": [0.2, 0.4, None]}, ["Cv"])
        self.assertEqual(list(stats["Cv"]), [1.0])
        self.assertAlmostEqual(stats["mean"][0], 0.3)
        self.assertAlmostEqual(stats["se"][0], statistics.stdev([0.2, 0.4]) / math.sqrt(2))


class Checkpoint(unittest.TestCase):
    def test_the_checkpoint_of_a_stopped_run_decodes(self):
        with tempfile.TemporaryDirectory() as scratch:
            db_path = os.path.join(scratch, "stopped.db")
            run = subprocess.Popen(
                [SWEEP, "run", STUDY, "--db", db_path, "--jobs", "1", "--set", "R_over_d=[4]",
                 "--set", "Cv=[0.5]", "--set", "directions=[\"forward\"]",
                 "--set", "run.measurement_time=100000"],
                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            deadline = time.monotonic() + 60
            started = False
            while time.monotonic() < deadline and not started:
                time.sleep(0.5)
                if os.path.exists(db_path):
                    try:
                        with sqlite3.connect(f"file:{db_path}?mode=ro", uri=True) as c:
                            started = c.execute("SELECT COUNT(*) FROM runs WHERE status = "
                                                "'running'").fetchone()[0] > 0
                    except sqlite3.Error:
                        pass
            time.sleep(1.0)  # some steps past the start
            run.send_signal(signal.SIGINT)
            _, err = run.communicate(timeout=60)
            self.assertTrue(started, err)
            self.assertEqual(run.returncode, 130, err)
            with sr.open(db_path) as db:
                run_id, sim_time = db.connection.execute(
                    "SELECT run_id, sim_time_s FROM checkpoints").fetchone()
                checkpoint = db.checkpoint(run_id)
                n = db.run_parameter(run_id, "N")
                dt = db.run_parameter(run_id, "dt")
            self.assertEqual(checkpoint.kind, "crowd")
            self.assertEqual(checkpoint.state.n_agents, n)
            self.assertEqual(checkpoint.state.time, sim_time)
            self.assertEqual(checkpoint.dt, dt)
            self.assertGreater(checkpoint.state.step, 0)
            # A sample at the end of every sample interval, the last one on the state.
            self.assertEqual(len(checkpoint.series),
                             checkpoint.state.step // checkpoint.steps_per_sample)
            self.assertAlmostEqual(checkpoint.series[-1, 0], checkpoint.state.time, delta=1e-9)
            self.assertTrue(np.all(np.diff(checkpoint.series[:, 0]) > 0))
            self.assertTrue(np.all(checkpoint.series[:, 1] >= 0))  # V is a modulus


if __name__ == "__main__":
    unittest.main(verbosity=2)
