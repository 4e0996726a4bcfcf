#!/usr/bin/env bash
# The random-kill loop: a small study is killed with SIGKILL at random moments
# at least KILLS times (default 10), resumed each time, then finished; its results and
# final states must equal an uninterrupted run's bit for bit, with no run lost, run twice
# or left running, and the database intact.
#   usage: random_kill.sh path/to/sweep [KILLS]
set -u
SWEEP=$(realpath "$1")
KILLS=${2:-10}
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"

# Twelve runs in four chains (two sizes, forward and backward), a few tenths of a second
# each, checkpointed every 20 ms, so that a kill lands in the middle of runs, of
# checkpoints and of the commits between them.
cat >loop.json <<'JSON'
{"name": "kill-loop", "kind": "hysteresis", "model": {"R_over_d": 4, "crowd_interval": 1},
 "run": {"steady_state": false, "equilibration_time": 1.5, "measurement_time": 1.5},
 "R_over_d": [4, 5], "Cv": [0.5, 2, 6]}
JSON
results_of() {
  "$SWEEP" query --csv --db "$1" "SELECT r.run_id, printf('%!.17g %!.17g %!.17g %!.17g', Vavg, Vavg_err, G, speed), hex(f.state) FROM results r LEFT JOIN final_states f USING (run_id) ORDER BY r.run_id"
}

start=$(date +%s%N)
"$SWEEP" run loop.json --db clean.db --jobs 2 >/dev/null 2>&1 || { echo "FAIL: the uninterrupted run failed"; exit 1; }
clean_ms=$((($(date +%s%N) - start) / 1000000))
echo "uninterrupted: $clean_ms ms"

kills=0
sessions=0
start=$(date +%s%N)
while :; do
  sessions=$((sessions + 1))
  "$SWEEP" run loop.json --db killed.db --jobs 2 --checkpoint-interval 0.02 >session.txt 2>&1 &
  pid=$!
  if [ $kills -lt "$KILLS" ]; then
    # A random moment in the session, at most a KILLS-th of the uninterrupted run's time:
    # the kills together then fall all over the study, and it is still unfinished after
    # the last one.
    delay=$(awk -v seed="$RANDOM" -v span="$clean_ms" -v kills="$KILLS" 'BEGIN { srand(seed); printf "%.3f", 0.05 + rand() * span / 1000 / kills }')
    sleep "$delay"
    if kill -9 $pid 2>/dev/null; then
      wait $pid 2>/dev/null
      kills=$((kills + 1))
      echo "kill $kills after $delay s"
      continue
    fi
  fi
  wait $pid
  code=$?
  if [ $code -ne 0 ]; then echo "FAIL: session $sessions ended with $code: $(cat session.txt)"; exit 1; fi
  [ $kills -ge "$KILLS" ] && break
  # The study finished before the last kill (a slow start-up, a fast machine): start over
  # on a fresh database, counting again.
  echo "finished before kill $((kills + 1)); starting over"
  rm -f killed.db killed.db-wal killed.db-shm killed.db.lock
  kills=0
  [ $sessions -gt 100 ] && { echo "FAIL: the study kept finishing before $KILLS kills"; exit 1; }
done
echo "killed $kills times in $sessions sessions, $((($(date +%s%N) - start) / 1000000)) ms"

failed=0
if [ "$(results_of killed.db)" = "$(results_of clean.db)" ]; then
  echo "ok   results and final states equal the uninterrupted run's, bit for bit"
else
  echo "FAIL results differ from the uninterrupted run's"
  diff <(results_of clean.db) <(results_of killed.db) | head -5
  failed=1
fi
runs=$("$SWEEP" query --csv --db killed.db "SELECT COUNT(*) || ' ' || SUM(status = 'done') FROM runs" | tail -1)
rows=$("$SWEEP" query --csv --db killed.db "SELECT COUNT(*) || ' ' || COUNT(DISTINCT run_id) FROM results" | tail -1)
left=$("$SWEEP" query --csv --db killed.db "SELECT COUNT(*) FROM checkpoints" | tail -1)
check=$("$SWEEP" query --csv --db killed.db "PRAGMA integrity_check" | tail -1)
[ "$runs" = "12 12" ] && echo "ok   12 runs, all done" || { echo "FAIL runs (total, done): $runs"; failed=1; }
[ "$rows" = "12 12" ] && echo "ok   one results row per run" || { echo "FAIL results rows (rows, runs): $rows"; failed=1; }
[ "$left" = "0" ] && echo "ok   no checkpoint left" || { echo "FAIL $left checkpoints left"; failed=1; }
[ "$check" = "ok" ] && echo "ok   integrity_check ok" || { echo "FAIL integrity: $check"; failed=1; }
exit $failed
