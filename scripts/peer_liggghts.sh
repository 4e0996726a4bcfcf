#!/bin/bash
# A peer check of the grain contact law against LIGGGHTS (Debian package liggghts): the same
# cases in both codes, side by side, with the same grains (5 mm, 2500 kg/m^3 spheres), stiffness
# (kn = 1000 N/m, kt = 2/7 kn), restitution, friction, wall particles and rotation. LIGGGHTS runs
# `gran model hooke/stiffness tangential history` with absolute damping (gamma from e as sweep's
# law sets it) and no tangential damping, in the plane z = 0; sweep runs its grain contact law
# (docs/model.md "Contact damping and friction") without the fluid (Cv = 0: LIGGGHTS has no drag
# toward the neighbours' mean velocity). Cases:
#   1. a head-on collision of two grains, and of a grain on a wall particle: the restitution;
#   2. a grain released on a floor of wall particles d/100 apart tilted 25 and 45 deg (mu 0.2,
#      no damping): its acceleration from 20 to 60 ms and its slip (rolling below tan = 7/2 mu);
#   3. a drum (D, half full, touching wall particles turning at Froude FR, mu, mu_wall, e) for
#      SEEDS seeds from the same settled state in both codes: regime, wall_follow, bed angle,
#      V_s and delta, measured by sweep's own code on both (on LIGGGHTS' dumps), their means and
#      spreads over the seeds; and both codes' speed (particle-steps/s, one core).
#
# Usage: scripts/peer_liggghts.sh [SEEDS=3] [FR=0.05] [D=0.1] [MU=0.5] [MU_WALL=0.5] [E=0.5]
#        [EQ_TURNS=1] [TURNS=1]
# Needs build/engine/libsweep_engine.a (cmake --build build --target sweep_engine), c++,
# liggghts, python3. About a minute per seed at the defaults on a 2-core machine.
set -euo pipefail
cd "$(dirname "$0")/.."
SEEDS=${1:-3} FR=${2:-0.05} D=${3:-0.1} MU=${4:-0.5} MU_WALL=${5:-0.5} E=${6:-0.5}
EQ_TURNS=${7:-1} TURNS=${8:-1}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
c++ -std=c++20 -O2 -Iengine/include -I/usr/include/eigen3 scripts/peer/sweep_peer.cpp \
  build/engine/libsweep_engine.a -lpthread -o "$work/sweep_peer"
PEER="$work/sweep_peer"
export OMP_NUM_THREADS=1

# The law's numbers as sweep sets them: m, dt = t_c/20, gamma for a pair of grains (m/2) and
# for a grain on a wall particle (m).
read -r M DT G_GRAIN G_WALL < <(python3 - "$E" <<'EOF'
import math, sys
e = float(sys.argv[1]); d = 0.005; kn = 1000.0
m = 2500 * math.pi / 6 * d**3
g = lambda meff: 0.0 if e >= 1 else 2 * math.sqrt(meff * kn) * -math.log(e) / math.sqrt(math.pi**2 + math.log(e)**2)
print(repr(m), repr(math.pi * math.sqrt(m / (2 * kn)) / 20), repr(g(m / 2)), repr(g(m)))
EOF
)
KT=$(python3 -c 'print(2/7*1000)')

header() {  # $1: friction between grains, $2: grain-wall friction, $3: box half-size [m]
  cat <<EOF
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
EOF
  [ -n "${4:-}" ] && echo "read_data $4" || cat <<EOF
region reg block -$3 $3 -$3 $3 -0.005 0.005 units box
create_box 2 reg
EOF
  cat <<EOF
neighbor 0.0025 bin
neigh_modify delay 0
fix m1 all property/global kn peratomtypepair 2 1000 1000 1000 1000
fix m2 all property/global kt peratomtypepair 2 $KT $KT $KT $KT
fix m3 all property/global gamman_abs peratomtypepair 2 $G_GRAIN $G_WALL $G_WALL $G_WALL
fix m4 all property/global gammat_abs peratomtypepair 2 0 0 0 0
fix m5 all property/global coefficientFriction peratomtypepair 2 $1 $2 $2 0
pair_style gran model hooke/stiffness tangential history absolute_damping on tangential_damping off
pair_coeff * *
timestep $DT
EOF
}
liggghts_run() { (cd "$work" && liggghts -in "$1" -log "$1.log" -screen none); }

echo "== 1. head-on collision at 0.1 m/s (restitution, sweep | LIGGGHTS)"
for e_case in 0.3 0.7 0.95; do
  read -r MC DTC GG GW < <(python3 - "$e_case" <<'EOF'
import math, sys
e = float(sys.argv[1]); d = 0.005; kn = 1000.0; m = 2500 * math.pi / 6 * d**3
g = lambda meff: 2 * math.sqrt(meff * kn) * -math.log(e) / math.sqrt(math.pi**2 + math.log(e)**2)
print(repr(m), repr(math.pi * math.sqrt(m / (2 * kn)) / 20), repr(g(m / 2)), repr(g(m)))
EOF
)
  for wall in 0 1; do
    s=$("$PEER" collision "$e_case" 0.5 "$wall" | awk '{print $2}')
    { G_GRAIN=$GG G_WALL=$GW DT=$DTC header 0.5 0.5 0.05
      cat <<EOF
create_atoms $((1 + wall)) single 0.003 0 0 units box
create_atoms 1 single -0.003 0 0 units box
set atom * diameter 0.005 density 2500
velocity all set 0 0 0
set atom 2 vx 0.1
EOF
      [ "$wall" = 0 ] && echo "set atom 1 vx -0.1"
      [ "$wall" = 0 ] && echo "fix integr all nve/sphere" || echo "group grain id 2
fix integr grain nve/sphere"
      cat <<EOF
run 2000
variable e equal (vx[1]-vx[2])/$([ "$wall" = 0 ] && echo 0.2 || echo 0.1)
print "restitution \${e}"
EOF
    } > "$work/in.collision"
    l=$(liggghts_run in.collision && grep '^restitution' "$work/in.collision.log" | tail -1 | awk '{print $2}')
    echo "e = $e_case $([ "$wall" = 0 ] && echo 'grain-grain' || echo 'grain-wall ')  sweep $s  LIGGGHTS $l"
  done
done

echo "== 2. a grain on a floor tilted theta, mu = 0.2, undamped (acceleration [m/s^2] and slip, sweep | LIGGGHTS)"
DTC=$DT GG=0 GW=0
for angle in 25 45; do
  read -r sa ss < <("$PEER" incline "$angle" 0.2 | awk '{print $2, $4}')
  steps=$(python3 -c "print(round(0.02 / $DTC))")
  { G_GRAIN=$GG G_WALL=$GW DT=$DTC header 0.2 0.2 0.05
    echo "create_atoms 1 single 0 0.0025 0 units box"
    python3 -c 'for k in range(-200, 601): print(f"create_atoms 2 single {k * 0.005 / 100!r} -0.0025 0 units box")'
    cat <<EOF
set atom * diameter 0.005 density 2500
velocity all set 0 0 0
group grain type 1
fix integr grain nve/sphere
fix gravi grain gravity 9.81 vector $(python3 -c "import math; t=math.radians($angle); print(math.sin(t), -math.cos(t), 0)")
compute om all property/atom omegaz
run $steps
variable v1 equal vx[1]
variable a1 equal \${v1}
variable a equal (vx[1]-v_a1)/((step-$steps)*$DTC+1e-30)
variable slip equal (vx[1]+c_om[1]*0.0025)/vx[1]
thermo_style custom step v_a v_slip
thermo $((2 * steps))
run $((2 * steps))
EOF
  } > "$work/in.incline"
  read -r la ls < <(liggghts_run in.incline && awk '/^Loop time/ {print last} {last = $2 " " $3}' "$work/in.incline.log" | tail -1)
  echo "theta $angle deg: sweep a = $sa slip = $ss | LIGGGHTS a = $la slip = $ls"
done

echo "== 3. drum D = $D m, half full, Fr = $FR, mu = $MU, mu_wall = $MU_WALL, e = $E, $EQ_TURNS + $TURNS turns, $SEEDS seeds"
rows="$work/rows"
: > "$rows"
for seed in $(seq "$SEEDS"); do
  CASE=("$seed" "$MU" "$MU_WALL" "$E" "$FR" "$D" "$EQ_TURNS" "$TURNS")
  read -r _ grains _ walls _ omega _ dt < <("$PEER" drum-data "$work/drum.data" "${CASE[@]}")
  sweep_out=$("$PEER" drum-run "${CASE[@]}")
  turn=$(python3 -c "import math; print(2 * math.pi / $omega)")
  per=$(python3 -c "print(round($turn / 100 / $dt))")
  total=$(python3 -c "print(round(($EQ_TURNS + $TURNS) * 100) * $per)")
  { header "$MU" "$MU_WALL" "$D" drum.data
    cat <<EOF
group grains type 1
group walls type 2
fix integr grains nve/sphere
fix gravi grains gravity 9.81 vector 0 -1 0
fix turn walls move rotate 0 0 0 0 0 1 $turn
dump d all custom $per drum.dump id type x y vx vy
dump_modify d sort id
run $total
EOF
  } > "$work/in.drum"
  liggghts_run in.drum
  lig_speed=$(python3 - "$work/in.drum.log" "$((grains + walls))" <<'EOF'
import re, sys
loop = re.findall(r"Loop time of ([\d.eE+-]+) on \d+ procs for (\d+) steps", open(sys.argv[1]).read())[-1]
print(f"{int(sys.argv[2]) * int(loop[1]) / float(loop[0]):.4g}")
EOF
)
  lig_out=$("$PEER" drum-measure "$work/drum.dump" "${CASE[@]}")
  echo "seed $seed sweep:    $sweep_out" | head -1
  echo "seed $seed LIGGGHTS: $lig_out (speed $lig_speed particle-steps/s)"
  echo "$seed $(echo "$sweep_out" | head -1) | $lig_out | $(echo "$sweep_out" | awk '/^speed/ {print $2}') $lig_speed" >> "$rows"
done
python3 - "$rows" <<'EOF'
import statistics as st, sys
rows = [l.split("|") for l in open(sys.argv[1])]
def fields(text):
    t = text.split()
    return {t[i]: t[i + 1] for i in range(0, len(t) - 1, 2)}
for side, name in ((0, "sweep"), (1, "LIGGGHTS")):
    f = [fields(r[side].split(None, 1)[1] if side == 0 else r[side]) for r in rows]
    out = [name + ":", "regimes " + ",".join(sorted({x["regime"] for x in f}))]
    for key in ("wall_follow", "bed_angle_deg", "V_s", "delta"):
        xs = [float(x[key]) for x in f]
        spread = st.stdev(xs) if len(xs) > 1 else float("nan")
        out.append(f"{key} {st.mean(xs):.4g} +- {spread:.2g}")
    print("  ".join(out))
speeds = [r[2].split() for r in rows]
print("speed (particle-steps/s, one core): sweep %.3g, LIGGGHTS %.3g (medians)" % (
    st.median(float(s[0]) for s in speeds), st.median(float(s[1]) for s in speeds)))
EOF
