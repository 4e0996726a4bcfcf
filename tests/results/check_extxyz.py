"""Reads an extended XYZ file of `sweep export` with ASE (an independent reader) and compares
it with a reference table the test wrote from the database:
    check_extxyz.py FILE.xyz REFERENCE.csv D
REFERENCE.csv: frame,time,kind,x,y,vx,vy,vcx,vcy,panic, one row per particle and frame
(frame -1: a final state, whose comment line has no Frame); D the particle diameter [m].
Besides the columns: the symbols ASE reads (H agent, Si grain, Fe wall), its velocities
(atoms.get_velocities(), from masses and momenta) and the cell (Lattice): 2 (max |x| + d)
by 2 (max |y| + d) over every frame, by d.
Exits 0 when every frame, particle and column agrees; prints what differs otherwise."""
import csv
import math
import sys

import ase.io

xyz_file, reference_file, d = sys.argv[1], sys.argv[2], float(sys.argv[3])
SYMBOLS = {"agent": "H", "grain": "Si", "wall": "Fe"}
frames = ase.io.read(xyz_file, index=":", format="extxyz")
reference = {}
with open(reference_file) as f:
    for row in csv.DictReader(f):
        reference.setdefault(int(row["frame"]), []).append(row)

problems = []
rows_all = [row for rows in reference.values() for row in rows]
cell = [2 * (max(abs(float(r["x"])) for r in rows_all) + d),
        2 * (max(abs(float(r["y"])) for r in rows_all) + d), d]
if len(frames) != len(reference):
    problems.append(f"{len(frames)} frames read, {len(reference)} expected")
for atoms, frame in zip(frames, sorted(reference)):
    rows = reference[frame]
    if len(atoms) != len(rows):
        problems.append(f"frame {frame}: {len(atoms)} particles, {len(rows)} expected")
        continue
    if atoms.info.get("Frame") != (frame if frame >= 0 else None):  # -1: a final state
        problems.append(f"frame {frame}: Frame={atoms.info.get('Frame')}")
    if not math.isclose(atoms.info["Time"], float(rows[0]["time"]), rel_tol=1e-14, abs_tol=1e-14):
        problems.append(f"frame {frame}: Time={atoms.info['Time']}, expected {rows[0]['time']}")
    expected_cell = [[cell[0], 0, 0], [0, cell[1], 0], [0, 0, cell[2]]]
    for a, b in zip(atoms.get_cell().tolist(), expected_cell):
        if not all(math.isclose(x, y, rel_tol=1e-14, abs_tol=1e-300) for x, y in zip(a, b)):
            problems.append(f"frame {frame}: cell {atoms.get_cell().tolist()}, expected "
                            f"{expected_cell}")
    if list(atoms.pbc) != [False, False, False]:
        problems.append(f"frame {frame}: pbc {atoms.pbc}")
    for name in ("type", "velo", "radius", "vc", "panic"):
        if name not in atoms.arrays:
            problems.append(f"frame {frame}: no column {name}")
    if problems:
        break
    pos, velo, vc = atoms.get_positions(), atoms.arrays["velo"], atoms.arrays["vc"]
    velocities, symbols = atoms.get_velocities(), atoms.get_chemical_symbols()
    for i, row in enumerate(rows):
        expected = {
            "x": (pos[i][0], row["x"]), "y": (pos[i][1], row["y"]),
            "vx": (velo[i][0], row["vx"]), "vy": (velo[i][1], row["vy"]),
            "velocities x": (velocities[i][0], row["vx"]),
            "velocities y": (velocities[i][1], row["vy"]),
            "vcx": (vc[i][0], row["vcx"]), "vcy": (vc[i][1], row["vcy"]),
            "panic": (atoms.arrays["panic"][i], row["panic"]),
        }
        for column, (read, wanted) in expected.items():
            if not math.isclose(read, float(wanted), rel_tol=1e-12, abs_tol=1e-15):
                problems.append(f"frame {frame} particle {i}: {column} {read}, expected {wanted}")
        if atoms.arrays["type"][i] != row["kind"]:
            problems.append(f"frame {frame} particle {i}: type {atoms.arrays['type'][i]}")
        if symbols[i] != SYMBOLS[row["kind"]]:
            problems.append(f"frame {frame} particle {i}: symbol {symbols[i]}, kind {row['kind']}")
        if pos[i][2] != 0 or velo[i][2] != 0 or velocities[i][2] != 0:
            problems.append(f"frame {frame} particle {i}: z not 0")
        if len(problems) > 10:
            break
if problems:
    print("\n".join(problems[:10]))
    sys.exit(1)
print(f"ok: {len(frames)} frames of {len(frames[0])} particles")
