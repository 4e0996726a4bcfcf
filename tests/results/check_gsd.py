"""Reads a GSD file of `sweep export --format gsd` with Debian's python3-gsd (gsd.hoomd, the
reader HOOMD-blue's users have) and compares it with a reference table the test wrote from
the database:
    check_gsd.py FILE.gsd REFERENCE.csv D M
REFERENCE.csv: frame,time,kind,x,y,vx,vy,vcx,vcy,panic, one row per particle and frame
(frame -1: a final state); D the particle diameter [m], M its mass [kg].
Checks per frame: N, types (agent or grain, then wall) and typeid, the 2-D box (dimensions 2,
Lx = 2 (max |x| + d), Ly = 2 (max |y| + d) over every frame, Lz = 0), positions and
velocities (float32, z = 0), diameter, mass, and the logged time, frame, vc and panic.
Exits 0 when everything agrees; prints what differs otherwise."""
import csv
import math
import sys

import gsd.hoomd
import numpy as np

gsd_file, reference_file, d, m = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
reference = {}
with open(reference_file) as f:
    for row in csv.DictReader(f):
        reference.setdefault(int(row["frame"]), []).append(row)
rows_all = [row for rows in reference.values() for row in rows]
Lx = 2 * (max(abs(float(r["x"])) for r in rows_all) + d)
Ly = 2 * (max(abs(float(r["y"])) for r in rows_all) + d)

problems = []
with gsd.hoomd.open(gsd_file, "rb") as trajectory:
    if len(trajectory) != len(reference):
        problems.append(f"{len(trajectory)} frames read, {len(reference)} expected")
    for snapshot, frame in zip(trajectory, sorted(reference)):
        rows = reference[frame]
        p = snapshot.particles
        if p.N != len(rows):
            problems.append(f"frame {frame}: N = {p.N}, expected {len(rows)}")
            break
        moving = "grain" if any(r["kind"] == "grain" for r in rows) else "agent"
        if p.types != [moving, "wall"]:
            problems.append(f"frame {frame}: types {p.types}")
        if snapshot.configuration.dimensions != 2:
            problems.append(f"frame {frame}: dimensions {snapshot.configuration.dimensions}")
        box = snapshot.configuration.box
        if not np.allclose(box, [Lx, Ly, 0, 0, 0, 0], rtol=1e-6, atol=0):
            problems.append(f"frame {frame}: box {list(box)}, expected {[Lx, Ly, 0, 0, 0, 0]}")
        if not math.isclose(float(snapshot.log["time"][0]), float(rows[0]["time"]), rel_tol=1e-15):
            problems.append(f"frame {frame}: log/time {snapshot.log['time']}")
        if int(snapshot.log["frame"][0]) != frame:
            problems.append(f"frame {frame}: log/frame {snapshot.log['frame']}")
        kinds = np.array([r["kind"] for r in rows])
        expected = {
            "typeid": (p.typeid, np.where(kinds == "wall", 1, 0)),
            "position": (p.position, np.array([[float(r["x"]), float(r["y"]), 0] for r in rows])),
            "velocity": (p.velocity, np.array([[float(r["vx"]), float(r["vy"]), 0] for r in rows])),
            "diameter": (p.diameter, np.full(len(rows), d)),
            "mass": (p.mass, np.full(len(rows), m)),
        }
        if moving == "agent":
            expected["log/particles/vc"] = (
                snapshot.log["particles/vc"],
                np.array([[float(r["vcx"]), float(r["vcy"])] for r in rows]))
            expected["log/particles/panic"] = (snapshot.log["particles/panic"],
                                               np.array([float(r["panic"]) for r in rows]))
        for name, (read, wanted) in expected.items():
            exact = name.startswith("log/") or name == "typeid"
            if read.shape != wanted.shape:
                problems.append(f"frame {frame}: {name} of shape {read.shape}, "
                                f"expected {wanted.shape}")
            elif not np.allclose(read, wanted, rtol=1e-15 if exact else 1e-6,
                                 atol=1e-300 if exact else 1e-7):
                error = np.abs(np.asarray(read, float) - wanted).reshape(len(rows), -1)
                k = int(np.argmax(error.max(1)))
                problems.append(f"frame {frame}: {name} of particle {k}: {read[k]}, "
                                f"expected {wanted[k]}")
        if problems:
            break
if problems:
    print("\n".join(problems[:10]))
    sys.exit(1)
print(f"ok: {len(reference)} frames of {len(rows_all) // len(reference)} particles")
