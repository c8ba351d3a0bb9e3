#!/bin/sh
# The fault matrix as acceptance (CMP-18..CMP-20).
# Usage: fault_matrix.sh SPINHOLD SOURCE_DIR WORK_DIR [verdicts]
#   without "verdicts": runs sim/campaigns/faults.toml and passes only when every case meets
#     its criteria (spinhold campaign exits 0);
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

if [ "$mode" = matrix ]; then
  "$spinhold" campaign "$src/sim/campaigns/faults.toml" --jobs 2 --no-plots --out "$work/faults"
  rc=$?
  [ -f "$work/faults/cases.csv" ] || fail "no cases.csv"
  [ $rc -eq 0 ] || fail "spinhold campaign exited $rc: the cases marked fail above miss their criteria"
  echo "fault_matrix: every case passes"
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
