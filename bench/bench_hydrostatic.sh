#!/usr/bin/env bash
# Benchmark (not a test): particle-steps per second of the hydrostatic case at about 20,000 and
# 80,000 particles, the share of the step in neighbour search, PPE assembly, PPE solve and the
# rest, mean CG iterations, and memory per particle. Prints a markdown table; never gates CI.
#
#   bench/bench_hydrostatic.sh [STEPS] [THREADS]      (defaults: 100 steps, 2 threads)
#
# BENCH_SET="PATH=VALUE ..." adds overrides to every run, for example a variant of the operators:
#   BENCH_SET="modules[0].operators.gradient=standard modules[0].operators.gradient_correction=0.2"
# BENCH_REPEAT=N runs the pair of sizes N times in turn (a row each) and prints the spread: on a
# shared machine one run's speed is not a figure (identical runs here differ by up to a third).
#
# Run on an otherwise idle machine: the figures are wall-clock times.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
slosh="${SLOSH:-$root/build/tools/slosh}"
steps="${1:-100}"
threads="${2:-2}"
extra=()
for o in ${BENCH_SET:-}; do extra+=(--set "$o"); done
repeat="${BENCH_REPEAT:-1}"
[[ "$repeat" =~ ^[1-9][0-9]*$ ]] || { echo "bench_hydrostatic.sh: BENCH_REPEAT: expected a positive integer, found \"$repeat\"" >&2; exit 2; }
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-active}"
# which build is measured: the figures belong to it (slosh version)
echo "build: $("$slosh" version | head -n 1); $threads thread(s), $(nproc) core(s), load average $(cut -d ' ' -f 1-3 /proc/loadavg)"
echo
echo "| l0 [mm] | particles | steps | particle-steps/s | neighbours | PPE assembly | PPE solve | rest | CG iterations | bytes/particle |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for ((r = 1; r <= repeat; ++r)); do
  for l0 in 0.002 0.001; do
    "$slosh" run "$root/cases/hydrostatic.json" --quiet --out "$out/$r-$l0" \
      --set "modules[0].particle_spacing=$l0" --set "simulation.max_steps=$steps" \
      --set simulation.threads="$threads" --set outputs.snapshots=false --set simulation.end_time=100 \
      ${extra[@]+"${extra[@]}"}
    /usr/bin/python3 - "$out/$r-$l0/summary.json" "$l0" "$out/speeds_$l0" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); t = s["mps"]["timing_s"]; tot = t["step_total"]
n = sum(s["particles"].values())
rest = tot - t["neighbour_search"] - t["ppe_assembly"] - t["ppe_solve"]
pct = lambda v: "%.0f%%" % (100 * v / tot)
print("| %.0f | %d | %d | %.3g | %s | %s | %s | %s | %.1f | %.0f |" % (
    1000 * float(sys.argv[2]), n, s["steps"], n * s["steps"] / tot, pct(t["neighbour_search"]),
    pct(t["ppe_assembly"]), pct(t["ppe_solve"]), pct(rest), s["ppe"]["mean_iterations"],
    s["memory"]["bytes_per_particle"]))
open(sys.argv[3], "a").write("%d %.6g\n" % (n, n * s["steps"] / tot))
PY
  done
done
if ((repeat > 1)); then
  echo
  for l0 in 0.002 0.001; do
    /usr/bin/python3 - "$out/speeds_$l0" "$l0" <<'PY'
import statistics, sys
rows = [line.split() for line in open(sys.argv[1])]
v = sorted(float(r[1]) for r in rows)
print("l0 = %.0f mm, %s particles: particle-steps/s over %d runs %.3g-%.3g, median %.3g" % (
    1000 * float(sys.argv[2]), rows[0][0], len(v), v[0], v[-1], statistics.median(v)))
PY
  done
fi
echo
echo "particle-steps/s counts every particle (fluid, wall, dummy) over the module's step time."
