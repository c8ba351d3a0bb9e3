#!/bin/sh
# The fault matrix as acceptance (CMP-18..CMP-20).
# Usage: fault_matrix.sh SPINHOLD SOURCE_DIR WORK_DIR [verdicts]
#   without "verdicts": runs sim/campaigns/faults.toml and passes when exactly the documented
#     cases (known_failing below) miss their criteria and the exit status says so;
#   with "verdicts": a two-case matrix over 60 s gives exit 0 when its case passes, exit 1 and
#     a "fail" row in cases.csv when one does not.
set -u
spinhold=$1
src=$2
work=$3
mode=${4:-matrix}
fail() { echo "fault_matrix: FAIL: $*" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work"

# The cases that miss their criteria today, each explained in docs/fault-matrix.md ("The
# failing cases"; issue 16 stays open on them). The test asserts exactly this set: a new
# failure fails it, and so does a listed case that starts passing (update the list and the
# document together).
known_failing=""

if [ "$mode" = matrix ]; then
  "$spinhold" campaign "$src/sim/campaigns/faults.toml" --jobs 2 --no-plots --out "$work/faults"
  rc=$?
  [ -f "$work/faults/cases.csv" ] || fail "no cases.csv"
  # The verdict is the last but one column (the last, "why", is quoted and may hold commas).
  failing=$(sed -n '2,$p' "$work/faults/cases.csv" | sed 's/,"[^"]*"$//' |
            awk -F, '$NF == "fail" { print $1 }' | sort | tr '\n' ' ')
  want=$(printf '%s\n' $known_failing | sed '/^$/d' | sort | tr '\n' ' ')
  [ "$failing" = "$want" ] || fail "failing cases are [$failing], docs/fault-matrix.md lists [$want]"
  if [ -n "$known_failing" ]; then
    [ $rc -eq 1 ] || fail "spinhold campaign exited $rc with failing cases (want 1)"
  else
    [ $rc -eq 0 ] || fail "spinhold campaign exited $rc (want 0)"
  fi
  echo "fault_matrix: the verdicts are the documented ones (failing: $known_failing)"
  exit 0
fi

head="[campaign]
kind = \"fault-matrix\"
scenario = \"$src/sim/scenarios/reference.toml\"
fsw_config = \"$src/sim/fsw-config/reference.cfg\"
duration_s = 60.0

[[case]]
name = \"none\"
expect = \"tolerate\"
"
printf '%s' "$head" > "$work/pass.toml"
"$spinhold" campaign "$work/pass.toml" --jobs 2 --no-plots --out "$work/pass" >/dev/null 2>&1
rc=$?
[ $rc -eq 0 ] || fail "a matrix whose case passes exited $rc"
grep -q '^none,tolerate,1,.*,pass,' "$work/pass/cases.csv" || fail "no pass row in cases.csv"

printf '%s\n[[case]]\nname = "dead-thrusters"\nexpect = "tolerate"\nrecovers = false\nscenario.event = [{ kind = "thruster_degraded", value = 0.0, start_s = 10.0 }]\n' \
  "$head" > "$work/fail.toml"
"$spinhold" campaign "$work/fail.toml" --jobs 2 --no-plots --out "$work/fail" > "$work/fail.txt" 2>&1
rc=$?
[ $rc -eq 1 ] || fail "a matrix with a failing case exited $rc (want 1)"
grep -q '^dead-thrusters,tolerate,0,.*,fail,"peak error' "$work/fail/cases.csv" \
  || fail "no fail row with its reason in cases.csv"
grep -q '"cases_failed": 1' "$work/fail/summary.json" || fail "summary.json: cases_failed is not 1"
grep -q '1 of 2 cases failed' "$work/fail.txt" || fail "the printed table does not count the failure"
echo "fault_matrix: verdicts and exit codes as specified"
