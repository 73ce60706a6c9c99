#!/usr/bin/python3
"""The four presets side by side (issue 3): the noise of a wall sensor and the volume drift, for
the hydrostatic tank and the standing wave. Writes docs/pressure-noise.md.

    /usr/bin/python3 scripts/pressure_noise_table.py [--runs DIR] [--quick]

Noise: standard deviation of the sensor about its running mean over a 0.1 s window, over the last
half of the run. Drift: the volume drift (n0 / mean n of interior fluid - 1) at the end, and its
least-squares rate over the second half. Every run uses the case file as shipped plus the
overrides in the table."""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import slosh_runs as sr  # noqa: E402

PRESETS = [
    ("mps", []),
    ("mps", ["modules[0].time_step.courant=0.05"]),
    ("cmps_hs", []),
    ("cmps_hs_hl", []),
    ("cmps_hs_hl_ecs", ["modules[0].operators.accumulated_error_gain=0"]),
    ("cmps_hs_hl_ecs", []),
    # classic MPS is stopped by checks.max_speed (a particle kicked to 30 m/s within steps); with
    # the check relaxed it runs on, which shows what its pressure looks like
    ("mps", ["modules[0].time_step.courant=0.05", "modules[0].checks.max_speed=1000"]),
]
CASES = [
    ("hydrostatic", "floor_middle", []),
    ("standing_wave", "left_floor", ["simulation.snapshot_interval=0"]),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", default=os.path.join(sr.ROOT, "runs", "pressure-noise"))
    ap.add_argument("--quick", action="store_true", help="half-length runs (a smoke test of the script)")
    ap.add_argument("--out", default=os.path.join(sr.ROOT, "docs", "pressure-noise.md"))
    ap.add_argument("--threads", type=int, default=1, help="threads per run (default 1)")
    ap.add_argument("--reuse", action="store_true", help="reuse the runs in --runs that have a summary.json")
    a = ap.parse_args()
    rows = []
    for case, sensor, case_sets in CASES:
        for k, (preset, extra) in enumerate(PRESETS):
            sets = ["modules[0].preset=" + preset] + case_sets + extra
            if a.quick:
                sets.append("simulation.end_time=0.5")
            tag = "%s_%d_%s" % (case, k, preset)
            out = os.path.join(a.runs, tag)
            print("running", case, preset, " ".join(extra), flush=True)
            if a.reuse and os.path.exists(os.path.join(out, "summary.json")):
                with open(os.path.join(out, "summary.json")) as f:
                    s = json.load(f)
            else:
                code, s = sr.run(os.path.join(sr.ROOT, "cases", case + ".json"), out, sets, threads=a.threads)
            row = {"case": case, "preset": preset, "extra": " ".join(extra) or "-", "end": sr.end_text(s)}
            if s is not None and s.get("end_reason") == "completed" and os.path.exists(os.path.join(out, "sensors.csv")):
                se = sr.read_series(os.path.join(out, "sensors.csv"))
                dg = sr.read_series(os.path.join(out, "diagnostics.csv"))
                t = se["time"]
                T = t[-1]
                row["noise"] = sr.running_mean_noise(t, se[sensor], 0.1, 0.5 * T, T)
                row["mean"] = float(se[sensor][t >= 0.5 * T].mean())
                row["drift"] = float(dg["fluid.volume_drift"][-1])
                row["rate"] = sr.slope(dg["time"], dg["fluid.volume_drift"], 0.5 * T)
                row["iters"] = s["ppe"]["mean_iterations"] if s.get("ppe") else float("nan")
                row["T"] = T
                row["wall"] = s["wall_time_s"]
            rows.append(row)
    with open(a.out, "w") as f:
        f.write("# Pressure noise and volume drift of the four presets\n\n")
        f.write("Written by `/usr/bin/python3 scripts/pressure_noise_table.py`%s; do not edit by hand.\n"
                % (" --quick (half-length runs)" if a.quick else ""))
        f.write("Each row runs the shipped case with `modules[0].preset` set and the overrides shown; every other key\n"
                "at its default. Noise: standard deviation of the wall sensor about its running mean (0.1 s window) over\n"
                "the second half of the run. Drift: volume drift at the end (n0 / mean n of interior fluid - 1;\n"
                "negative = compressed) and its rate over the second half. `accumulated_error_gain=0` is the seed's\n"
                "PPE exactly (formulation.md, section 5).\n\n")
        f.write("| case | preset | overrides | ended | sensor mean [Pa] | noise [Pa] | drift | drift rate [1/s] | CG iterations | wall time [s] |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            if "noise" in r:
                f.write("| %s | `%s` | %s | %s | %.1f | %.1f | %+.4f | %+.5f | %.0f | %.0f |\n"
                        % (r["case"], r["preset"], r["extra"], r["end"], r["mean"], r["noise"], r["drift"],
                           r["rate"], r["iters"], r["wall"]))
            else:
                f.write("| %s | `%s` | %s | %s | | | | | | |\n" % (r["case"], r["preset"], r["extra"], r["end"]))
    print("wrote", a.out)


if __name__ == "__main__":
    main()
