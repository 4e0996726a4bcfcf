#!/bin/bash
# The README's performance table, measured: `sweep bench` (default crowd_interval and exact)
# and the LAMMPS peer (workloads `combined`, `contact` and `respa`, 1 and 2 MPI ranks), interleaved
# round by round on this machine, plus two one-thread sweep benches side by side (one per
# CPU: what the machine gives two independent runs). Prints every round and the medians.
#
# Usage: [SWEEP_BIN=build/sweep] scripts/bench_side_by_side.sh [ROUNDS=3] [LAMMPS_INPUTS=../shared/bench/lammps]
# Needs build/sweep, lmp (Debian package lammps), mpirun and python3. Minutes per round.
set -euo pipefail
cd "$(dirname "$0")/.."
ROUNDS=${1:-3}
INPUTS=$(realpath "${2:-../shared/bench/lammps}")
SWEEP=$(realpath "${SWEEP_BIN:-build/sweep}")  # SWEEP_BIN: another build, e.g. -DSWEEP_AVX2_ONLY=ON
STEPS=4000                                          # sweep: timed steps (2000 warm-up first)
# Inner steps of each workload; `respa` is the peer of the second clock: workload `overlay`
# (contact and the Gaussian pair term as two styles of one hybrid) under run_style respa,
# the contact force every step and the Gaussian every 20th (its outer step, 20 dt).
declare -A LMP_STEPS=([combined]=4000 [contact]=100000 [respa]=20000)
declare -A LMP_INNER=([combined]=1 [contact]=1 [respa]=20)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$INPUTS"/in.disks "$INPUTS"/pair_*.in "$INPUTS"/gen.py "$work"/
(cd "$work" && python3 gen.py >/dev/null)
sed 's/^timestep .*/run_style       respa 2 20 hybrid 1 2\ntimestep        2.0e-2/' \
  "$work/in.disks" >"$work/in.respa"
export OMP_NUM_THREADS=1

sweep_bench() {  # threads [taskset cpus] -> "default exact"
  local run=("$SWEEP" bench --threads "$1" --steps $STEPS --json)
  [ $# -gt 1 ] && run=(taskset -c "$2" "${run[@]}" --no-pin)
  "${run[@]}" | python3 -c 'import json,sys; d=json.load(sys.stdin); print(d["particle_steps_per_s"], d["exact_particle_steps_per_s"])'
}
lammps() {  # workload ranks -> particle-steps/s (inner steps) of the timed (second) run
  local inner=${LMP_INNER[$1]} run=(lmp) input=in.disks wl=$1
  local n=$((LMP_STEPS[$1] / inner))
  [ "$1" = respa ] && input=in.respa wl=overlay
  [ "$2" -gt 1 ] && run=(mpirun --allow-run-as-root -np "$2" --bind-to core lmp)
  (cd "$work" && "${run[@]}" -in $input -var wl $wl -var nsteps "$n" -log "$1.log" -screen none)
  python3 - "$work/$1.log" "$inner" <<'EOF'
import re, sys
loops = re.findall(r"Loop time of ([\d.eE+-]+) on \d+ procs for (\d+) steps", open(sys.argv[1]).read())
print(6120 * int(sys.argv[2]) * int(loops[-1][1]) / float(loops[-1][0]))
EOF
}

rows="$work/rows"
for round in $(seq "$ROUNDS"); do
  read -r s1 e1 < <(sweep_bench 1)
  read -r s2 e2 < <(sweep_bench 2)
  sweep_bench 1 0 >"$work/cpu0" &
  sweep_bench 1 1 >"$work/cpu1"
  wait
  read -r a0 _ <"$work/cpu0"
  read -r a1 _ <"$work/cpu1"
  c1=$(lammps combined 1); c2=$(lammps combined 2)
  k1=$(lammps contact 1); k2=$(lammps contact 2)
  r1=$(lammps respa 1); r2=$(lammps respa 2)
  echo "$s1 $s2 $e1 $e2 $c1 $c2 $k1 $k2 $a0 $a1 $r1 $r2" | tee -a "$rows" | awk '{printf "round: sweep %.3g / %.3g (%.2fx), exact %.3g / %.3g (%.2fx), LAMMPS combined %.3g / %.3g, contact %.3g / %.3g, respa %.3g / %.3g, two 1-thread runs side by side %.3g + %.3g\n", $1, $2, $2/$1, $3, $4, $4/$3, $5, $6, $7, $8, $11, $12, $9, $10}'
done

python3 - "$rows" "$ROUNDS" <<'EOF'
import statistics as st, sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1])]
m = lambda i: st.median(r[i] for r in rows)
ratio = lambda i, j: st.median(r[j] / r[i] for r in rows)
print(f"\nMedians of {sys.argv[2]} rounds (particle-steps/s; scaling: median of the rounds' ratios):\n")
print("| | 1 thread / rank | 2 threads / ranks | scaling |\n| --- | --- | --- | --- |")
print(f"| sweep, crowd_interval 20 (the default) | {m(0):.3g} | {m(1):.3g} | {ratio(0, 1):.2f}x |")
print(f"| sweep, crowd_interval 1 (exact) | {m(2):.3g} | {m(3):.3g} | {ratio(2, 3):.2f}x |")
print(f"| LAMMPS `combined` | {m(4):.3g} | {m(5):.3g} | {ratio(4, 5):.2f}x |")
print(f"| LAMMPS `contact` (contact force only) | {m(6):.3g} | {m(7):.3g} | {ratio(6, 7):.2f}x |")
print(f"| sweep default / LAMMPS `combined` | {ratio(4, 0):.1f}x | {ratio(5, 1):.1f}x | |")
print(f"| sweep exact / LAMMPS `combined` | {ratio(4, 2):.1f}x | {ratio(5, 3):.1f}x | |")
print(f"| LAMMPS `respa` (contact every step, Gaussian every 20th) | {m(10):.3g} | {m(11):.3g} | {ratio(10, 11):.2f}x |")
print(f"| sweep default / LAMMPS `contact` | {ratio(6, 0):.2f}x | {ratio(7, 1):.2f}x | |")
print(f"| sweep default / LAMMPS `respa` | {ratio(10, 0):.1f}x | {ratio(11, 1):.1f}x | |")
print(f"\nTwo 1-thread sweep runs side by side (CPU 0 + CPU 1): {m(8):.3g} + {m(9):.3g}; "
      f"2 threads over their sum: {st.median(r[1] / (r[8] + r[9]) for r in rows):.2f}")
EOF
