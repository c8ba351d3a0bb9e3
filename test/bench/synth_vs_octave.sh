#!/bin/sh
# `spinhold synth` against Octave's ncfsyn on the same design, side by side in one run
# (docs/performance.md, "Synthesis"). Each round times, as whole processes, one
#   spinhold synth sim/design/reference.toml --out DIR          (continuous and discrete
#     designs, all checks, margins, 1000 dispersions, report, header and the five plots)
#   octave-cli: pkg load control; the same plant and W1, Gs = prescale(G W1) (SLICOT TB01ID,
#     as synth balances), [K, N, gamma] = ncfsyn(Gs, [], [], 1.1) (SB10ID; gamma = ||N||inf)
# alternately, and prints the medians and their ratio. Octave does the continuous design only:
# its discrete ncfsyn (SB10KD) refuses this shaped plant ("6: the closed-loop system is
# unstable", SB10KD's INFO = 6, which synth does not use either: SYN-06), and on the raw
# unscaled G W1 its continuous one fails the same way.
#
#   test/bench/synth_vs_octave.sh [BUILD_DIR] [ROUNDS]     (default build/host-release, 7)
#
# Skips (exit 0, a line starting "SKIP") when octave-cli or its control package is missing:
#   apt-get install octave octave-control
set -eu
build=${1:-build/host-release}
rounds=${2:-7}
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=$build/sim/spinhold
[ -x "$bin" ] || { echo "synth_vs_octave: $bin not built" >&2; exit 2; }
if ! command -v octave-cli >/dev/null 2>&1; then
  echo "SKIP synth_vs_octave: octave-cli not installed (apt-get install octave octave-control)"
  exit 0
fi
if ! octave-cli --no-gui --quiet --eval 'pkg load control' >/dev/null 2>&1; then
  echo "SKIP synth_vs_octave: Octave's control package missing (apt-get install octave-control)"
  exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
design=$root/sim/design/reference.toml
"$bin" synth "$design" --out "$tmp/ref" >/dev/null

# The design's numbers from the report: inertia about G, ω0, ωc, a, γ factor (inertia
# diagonaliser, W2 = 1: the reference design).
cat >"$tmp/ncf.m" <<OCT
pkg load control
r = jsondecode(fileread('$tmp/ref/report.json'));
I = r.plant.inertia_kgm2; w0 = r.plant.omega0_radps(:);
wc = r.design.crossover_radps; a = r.design.integral_corner_radps;
f = r.design.gamma_factor;
sk = @(v) [0 -v(3) v(2); v(3) 0 -v(1); -v(2) v(1) 0];
G = ss(sk(I * w0) / I - sk(w0), eye(3), inv(I), zeros(3));
W = wc^2 / sqrt(wc^2 + a^2) * I;
W1 = ss(zeros(3), eye(3), a * W, W);
Gs = prescale(G * W1);
[K, N, gamma] = ncfsyn(Gs, [], [], f);
printf('octave: continuous ||N||inf = %.10g\n', gamma);
OCT

now_ns() { date +%s%N; }
: >"$tmp/spinhold.t"
: >"$tmp/octave.t"
i=0
while [ "$i" -lt "$rounds" ]; do
  t0=$(now_ns); "$bin" synth "$design" --out "$tmp/run" >/dev/null; t1=$(now_ns)
  echo $(( (t1 - t0) / 1000000 )) >>"$tmp/spinhold.t"
  t0=$(now_ns); octave-cli --no-gui --quiet "$tmp/ncf.m" >"$tmp/octave.out" 2>&1; t1=$(now_ns)
  echo $(( (t1 - t0) / 1000000 )) >>"$tmp/octave.t"
  i=$((i + 1))
done
median() { sort -n "$1" | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
ms=$(median "$tmp/spinhold.t")
mo=$(median "$tmp/octave.t")
cat "$tmp/octave.out"
grep -o '"hinf_norm_N": [0-9.e+-]*' "$tmp/run/report.json" | sed 's/^/spinhold: /'
echo "rounds $rounds, wall ms per process, median: spinhold synth $ms, octave ncfsyn + ||N||inf $mo," \
     "ratio $(awk -v a="$ms" -v b="$mo" 'BEGIN {printf "%.2f", a / b}')"
echo "  spinhold: $(tr '\n' ' ' <"$tmp/spinhold.t")"
echo "  octave:   $(tr '\n' ' ' <"$tmp/octave.t")"
