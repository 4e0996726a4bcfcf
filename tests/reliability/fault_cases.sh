# Sourced by the fault-injection scripts: each case prints "ok" or "FAIL"; `failed` counts
# the failures. Needs WORK (a scratch folder) to be set.
failed=0
pass() { echo "ok   $1"; }
fail() {
  echo "FAIL $1"
  failed=$((failed + 1))
}

# run_case NAME EXPECTED_CODE PATTERN CMD...: the command's exit code must be EXPECTED_CODE
# and its stderr+stdout must match the extended regex PATTERN (empty: anything).
run_case() {
  local name=$1 code=$2 pattern=$3
  shift 3
  "$@" >"$WORK/out.txt" 2>&1
  local got=$?
  if [ "$got" -ne "$code" ]; then
    fail "$name: exit $got, expected $code: $(head -c 400 "$WORK/out.txt")"
  elif [ -n "$pattern" ] && ! grep -Eq -- "$pattern" "$WORK/out.txt"; then
    fail "$name: output lacks /$pattern/: $(head -c 400 "$WORK/out.txt")"
  else
    pass "$name"
  fi
}
