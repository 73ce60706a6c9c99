#!/usr/bin/python3
"""The standing-wave period over three resolutions (issue 3): runs cases/standing_wave.json at
l0 = 10, 7.14 and 5 mm (add 2.5 mm with --fine: about 20 min per run on one core) with its own gradient (`standard`, settled start) and with the default
gradient `cmps_sum` from the lattice, fits the first-mode period to (left - right)/2 and writes
docs/standing-wave-convergence.md.

    /usr/bin/python3 scripts/standing_wave_convergence.py [--runs DIR] [--fine] [--threads N]"""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import slosh_runs as sr  # noqa: E402

L, H, G = 0.5, 0.25, 9.81
SPACINGS = [0.01, 0.00714285714285714, 0.005]
VARIANTS = [
    ("standard, settled (the case)", []),
    ("cmps_sum (default), lattice start", ["modules[0].operators.gradient=cmps_sum",
                                           "modules[0].scene.relaxation.duration=0"]),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", default=os.path.join(sr.ROOT, "runs", "standing-wave-convergence"))
    ap.add_argument("--out", default=os.path.join(sr.ROOT, "docs", "standing-wave-convergence.md"))
    ap.add_argument("--fine", action="store_true", help="add l0 = 2.5 mm")
    ap.add_argument("--threads", type=int, default=1, help="threads per run (default 1)")
    a = ap.parse_args()
    k = np.pi / L
    w = np.sqrt(G * k * np.tanh(k * H))
    theory = 2 * np.pi / w
    rows = []
    for name, extra in VARIANTS:
        for l0 in SPACINGS + ([0.0025] if a.fine else []):
            # gauges 5.5 l0 from the walls at 5 mm; keep them at the same place at every spacing
            sets = ["modules[0].particle_spacing=%g" % l0, "simulation.snapshot_interval=0"] + extra
            out = os.path.join(a.runs, "%s_%g" % (name.split(",")[0].split(" ")[0], l0))
            print("running", name, l0, flush=True)
            code, s = sr.run(os.path.join(sr.ROOT, "cases", "standing_wave.json"), out, sets, threads=a.threads)
            row = {"variant": name, "l0": l0, "end": sr.end_text(s)}
            if s is not None and os.path.exists(os.path.join(out, "gauges.csv")):
                gg = sr.read_series(os.path.join(out, "gauges.csv"))
                e = 0.5 * (gg["left"] - gg["right"])
                wf = sr.fitted_frequency(gg["time"], e, 0.7 * w, 1.4 * w)
                row.update(period=2 * np.pi / wf, error=100 * (2 * np.pi / wf / theory - 1),
                           particles=sum(s["particles"].values()), wall=s["wall_time_s"],
                           iters=s["ppe"]["mean_iterations"])
            rows.append(row)
    with open(a.out, "w") as f:
        f.write("# Standing wave: first-mode period over three resolutions\n\n")
        f.write("Written by `/usr/bin/python3 scripts/standing_wave_convergence.py`; do not edit by hand.\n\n")
        f.write("`cases/standing_wave.json` (L = 0.5 m, h = 0.25 m, a = 0.01 m) with `particle_spacing` set;\n"
                "linear theory T1 = %.4f s. The period is fitted (sin, cos, constant) to (left - right)/2 of the\n"
                "two gauges over the run's 1.7 s (two periods).\n\n" % theory)
        f.write("| gradient, start | l0 [mm] | particles | fitted T1 [s] | error | CG iterations | wall time [s] | ended |\n")
        f.write("|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            if "period" in r:
                f.write("| %s | %.1f | %d | %.4f | %+.2f %% | %.0f | %.0f | %s |\n" % (
                    r["variant"], 1000 * r["l0"], r["particles"], r["period"], r["error"], r["iters"], r["wall"],
                    r["end"][:50]))
            else:
                f.write("| %s | %.1f | | | | | | %s |\n" % (r["variant"], 1000 * r["l0"], r["end"][:80]))
    print("wrote", a.out)


if __name__ == "__main__":
    main()
