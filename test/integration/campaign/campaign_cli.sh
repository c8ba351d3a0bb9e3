#!/usr/bin/env bash
# `spinhold campaign` end to end (CMP-01, CMP-02, CMP-08, CMP-09, CMP-13, CMP-16):
#   1. the 64-run smoke campaign of robust.toml, with plots;
#   2. the same 16 runs with 1 and 2 threads, as two shards merged, and (MPI build) as 2 MPI
#      ranks: every result file byte-identical;
#   3. --run K gives the campaign's row for run K, and writes its resolved scenario;
#   4. bad campaign files exit 2 with file:line: key.
# Usage: campaign_cli.sh SPINHOLD SOURCE_DIR WORK_DIR
set -euo pipefail
spinhold=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
robust=$src/sim/campaigns/robust.toml
fail() { echo "campaign_cli: FAIL: $*" >&2; exit 1; }

# 1. Smoke: 64 runs of the 20-minute reference, plots included. Issue 15's goals at this size
#    are robust.toml's [goals]: the command exits 1 when one is missed (CMP-27).
"$spinhold" campaign "$robust" --runs 64 --jobs 2 --out "$work/smoke" > "$work/smoke.txt" ||
  { cat "$work/smoke.txt"; fail "smoke: exit status $? (a goal missed?)"; }
for f in runs.csv runs.jsonl summary.json campaign.json peak_error_cdf.png impulse_ratio_hist.png \
         scatter_1.png; do
  [ -s "$work/smoke/$f" ] || fail "smoke: $f missing"
done
[ "$(wc -l < "$work/smoke/runs.jsonl")" -eq 64 ] || fail "smoke: not 64 rows"
grep -q '"failed": 0' "$work/smoke/summary.json" || fail "smoke: runs failed"
python3 - "$work/smoke/summary.json" <<'PY' || fail "smoke: robust-performance goals missed"
import json, sys
s = json.load(open(sys.argv[1]))
f = s["figures"]
goals = {g["goal"]: g for g in s["goals"]}
ok = (s["goals_met"] and all(g["met"] for g in goals.values()) and len(goals) == 5
      and s["stable"] == 64 and f["safe_s"]["max"] == 0.0 and f["peak_error_rel"]["max"] <= 5e-3)
print("smoke: stable %d, safe_s max %g, peak max %.3g, goals met: %s" % (
    s["stable"], f["safe_s"]["max"], f["peak_error_rel"]["max"], s["goals_met"]))
sys.exit(0 if ok else 1)
PY

# 1b. A goal the smoke runs cannot meet: exit 1, and each missing run listed with a cause and
#     its reproduce command (CMP-26, CMP-27).
sed -e 's/^peak_error_rel_p99 = .*/peak_error_rel_p99 = 1e-9/' -e "s#\"\\.\\./#\"$src/sim/#" \
  "$robust" > "$work/strict.toml"
set +e
"$spinhold" campaign "$work/strict.toml" --runs 4 --jobs 2 --no-plots --out "$work/strict" \
  > "$work/strict.txt" 2> "$work/strict.err"
rc=$?
set -e
[ "$rc" -eq 1 ] || { cat "$work/strict.txt" "$work/strict.err"; fail "strict goal: exit $rc, not 1"; }
grep -q 'goal peak_error_rel_p99 .*NOT MET' "$work/strict.txt" || fail "strict goal: not reported"
[ "$(grep -c -- '--run [0-3] --out' "$work/strict.txt")" -eq 4 ] ||
  { cat "$work/strict.txt"; fail "strict goal: not every run listed with its reproduce command"; }
grep -q 'likely: \|no drawn value' "$work/strict.txt" || fail "strict goal: no cause line"

# 2. Byte identity: jobs, shards + merge, MPI ranks.
"$spinhold" campaign "$robust" --runs 16 --jobs 1 --no-plots --out "$work/j1" 2>/dev/null >/dev/null
"$spinhold" campaign "$robust" --runs 16 --jobs 2 --no-plots --out "$work/j2" 2>/dev/null >/dev/null
"$spinhold" campaign "$robust" --runs 16 --shard 0/2 --no-plots --out "$work/s0" >/dev/null 2>&1
"$spinhold" campaign "$robust" --runs 16 --shard 1/2 --no-plots --out "$work/s1" >/dev/null 2>&1
"$spinhold" campaign merge "$work/s1" "$work/s0" --no-plots --out "$work/merged" >/dev/null
compare() {
  for f in runs.csv runs.jsonl summary.json campaign.json; do
    cmp "$work/j1/$f" "$work/$1/$f" || fail "$1/$f differs from the 1-thread run"
  done
}
compare j2
compare merged
if command -v mpirun >/dev/null; then
  if ldd "$spinhold" | grep -q libmpi; then
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
      mpirun --oversubscribe -n 2 "$spinhold" campaign "$robust" --runs 16 --jobs 1 --no-plots \
      --out "$work/mpi2" >/dev/null 2>&1 || fail "mpirun -n 2 failed"
    compare mpi2
    echo "campaign_cli: MPI 2 ranks byte-identical"
  else
    echo "campaign_cli: spinhold built without MPI: MPI comparison not run"
  fi
fi

# 3. --run K reproduces its row.
"$spinhold" campaign "$robust" --run 5 --no-plots --out "$work/run5" >/dev/null
[ -s "$work/run5/scenario.toml" ] && [ -s "$work/run5/fsw.cfg" ] || fail "--run: resolved files missing"
want=$(sed -n 6p "$work/j1/runs.jsonl")
got=$(python3 -c 'import json,sys; print(json.dumps(json.load(open(sys.argv[1])),separators=(",",":")))' "$work/run5/result.json")
[ "$(python3 -c 'import json,sys; print(json.loads(sys.argv[1])==json.loads(sys.argv[2]))' "$want" "$got")" = True ] \
  || fail "--run 5 differs from the campaign's row 5"
# ... and `spinhold sim` on the resolved scenario gives the same peak error.
"$spinhold" sim "$work/run5/scenario.toml" --inproc --no-plots --out "$work/run5/sim" >/dev/null
python3 - "$work/run5/sim/summary.json" "$work/run5/result.json" <<'PY' || fail "sim on the resolved scenario differs"
import json, sys
s = json.load(open(sys.argv[1])); r = json.load(open(sys.argv[2]))
assert s["rate_error"]["peak_rel"] == r["metrics"]["peak_error_rel"], (s["rate_error"]["peak_rel"], r["metrics"]["peak_error_rel"])
PY

# 4. Bad files: exit 2, file:line: key: why.
bad() {
  printf '%s\n' "$2" > "$work/bad.toml"
  set +e
  msg=$("$spinhold" campaign "$work/bad.toml" --no-plots --out "$work/bad" 2>&1)
  rc=$?
  set -e
  [ $rc -eq 2 ] || fail "$1: exit $rc, expected 2 ($msg)"
  echo "$msg" | grep -q "$3" || fail "$1: message '$msg' lacks '$3'"
}
head="[campaign]
scenario = \"$src/sim/scenarios/reference.toml\"
runs = 2"
bad unknown "$head
[[dispersion]]
scenario = \"spin.rate_radps\"
dist = \"uniform\"
min = 1
mux = 2" "bad.toml:.*dispersion\[0\].mux"
bad inverted "$head
[[dispersion]]
scenario = \"spin.rate_radps\"
dist = \"uniform\"
min = 2
max = 1" "bad.toml:8:.*dispersion\[0\].max: inverted range"
bad sigma "$head
[[dispersion]]
scenario = \"spin.rate_radps\"
dist = \"normal\"
mean = 1
sigma = -0.5" "bad.toml:8:.*dispersion\[0\].sigma: must not be negative"
echo "campaign_cli: all passed"
