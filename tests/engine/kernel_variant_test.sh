#!/usr/bin/env bash
# The crowd kernel's clones under emulated CPUs (qemu-x86_64, Debian qemu-user): the AVX2
# clone (-cpu Haswell) gives the same bits as this CPU's clone and the same run ids; the
# baseline clone (-cpu qemu64, no FMA) gives other bits, and so other run ids.
#   kernel_variant_test.sh SWEEP_BINARY STUDY.json
set -euo pipefail
sweep=$1 study=$2
if ! command -v qemu-x86_64 >/dev/null; then
  echo "qemu-x86_64 not installed (apt-get install qemu-user): skipped"
  exit 77
fi
native_kernel=$("$sweep" --version | sed -n 's/^crowd kernel: //p')
if [ "$native_kernel" != "x86-64-v4" ] && [ "$native_kernel" != "x86-64-v3" ]; then
  echo "this CPU runs the $native_kernel clone; the test compares against AVX2/AVX-512: skipped"
  exit 77
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/c.json" <<'JSON'
{"model": {"density": 3, "beta": 0.01, "R_over_d": 5, "Cv": 2},
 "run": {"steady_state": false, "equilibration_time": 2, "measurement_time": 1, "sample_interval": 0.25}}
JSON
run() {  # CPU (or "" for this one), output folder
  local prefix=()
  [ -n "$1" ] && prefix=(qemu-x86_64 -cpu "$1")
  "${prefix[@]}" "$sweep" simulate "$dir/c.json" --out "$dir/$2" >/dev/null 2>"$dir/$2.log"
  "${prefix[@]}" "$sweep" --version 2>/dev/null | sed -n 's/^crowd kernel: //p' > "$dir/$2.kernel"
  "${prefix[@]}" "$sweep" run "$study" --dry-run --dot 2>/dev/null | grep -o '"[0-9a-f]\{16,\}"' | sort -u > "$dir/$2.ids"
}
run "" native
run Haswell avx2
run qemu64 baseline
status=0
[ "$(cat "$dir/avx2.kernel")" = "x86-64-v3" ] || { echo "-cpu Haswell ran $(cat "$dir/avx2.kernel")"; status=1; }
[ "$(cat "$dir/baseline.kernel")" = "x86-64" ] || { echo "-cpu qemu64 ran $(cat "$dir/baseline.kernel")"; status=1; }
cmp -s "$dir/native/state.csv" "$dir/avx2/state.csv" || { echo "the AVX2 clone's final state differs from $native_kernel's"; status=1; }
cmp -s "$dir/native/state.csv" "$dir/baseline/state.csv" && { echo "the baseline clone's final state equals $native_kernel's: FMA did not matter?"; status=1; }
[ -s "$dir/native.ids" ] || { echo "no run ids from --dry-run --dot"; status=1; }
cmp -s "$dir/native.ids" "$dir/avx2.ids" || { echo "the AVX2 clone gives other run ids"; status=1; }
comm -12 "$dir/native.ids" "$dir/baseline.ids" | grep -q . && { echo "the baseline clone reuses run ids of $native_kernel"; status=1; }
[ $status = 0 ] && echo "ok: $native_kernel and x86-64-v3 agree bit for bit and share run ids; x86-64 differs and has its own"
exit $status
