#!/usr/bin/env bash
# Applies each mutant of mutants.txt in turn (or only the ids given), rebuilds, runs the
# whole suite and prints which tests killed it; the file is restored after each. Run from the
# repository root with a configured build/ (cmake --preset release). Mutates the work tree:
# commit nothing while it runs.
set -u
cd "$(dirname "$0")/../.."
list=tests/mutation/mutants.txt
quick_db=build/tests/results/quick-studies.db  # the results tests' cached database
while IFS= read -r entry; do
  [[ -z "$entry" || "$entry" == \#* ]] && continue
  id=${entry%% @@ *}; rest=${entry#* @@ }
  file=${rest%% @@ *}; rest=${rest#* @@ }
  line=${rest%% @@ *}; rest=${rest#* @@ }
  old=${rest%% @@ *}; new=${rest#* @@ }
  if [[ $# -gt 0 && ! " $* " == *" $id "* ]]; then continue; fi
  if ! sed -n "${line}p" "$file" | grep -qF -- "$old"; then
    echo "$id: $file:$line does not hold '$old'; skipped"; continue
  fi
  cp "$file" "$file.unmutated"
  OLD="$old" NEW="$new" LINE="$line" perl -pi -e \
    'if ($. == $ENV{LINE}) { my $o = quotemeta $ENV{OLD}; s/$o/$ENV{NEW}/ }' "$file"
  rm -f "$quick_db"
  if ! cmake --build build -j2 </dev/null >"/tmp/mutant-$id.build.log" 2>&1; then
    echo "$id: $file:$line: does not compile (killed by the compiler)"
  else
    ctest --test-dir build -j2 --timeout 600 </dev/null >"/tmp/mutant-$id.test.log" 2>&1
    killed=$(sed -n '/The following tests FAILED/,$p' "/tmp/mutant-$id.test.log" |
             grep -oE '[0-9]+ - [^ ]+' | cut -d' ' -f3 | sort -u | paste -sd, -)
    if [[ -n "$killed" ]]; then echo "$id: $file:$line: killed by $killed"
    else echo "$id: $file:$line: SURVIVED"; fi
  fi
  mv "$file.unmutated" "$file"
  touch "$file"
done <"$list"
rm -f "$quick_db"
