#!/usr/bin/python3
"""Plot of the default case: the first sensor's pressure against time, with the reference the
case states (rho g H for the hydrostatic tank). Writes RUN/sensor.png.

    /usr/bin/python3 scripts/plot_default_case.py RUN_DIR"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import slosh_runs as sr  # noqa: E402


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    run = sys.argv[1]
    cfg = json.load(open(os.path.join(run, "config.json")))
    fluid = next(m for m in cfg["modules"] if m["type"] == "mps")
    sensor = fluid["sensors"][0]["name"]
    s = sr.read_series(os.path.join(run, "sensors.csv"))
    rho, g = fluid["fluid"]["density"], fluid["gravity"]
    depth = max(b["y"][1] for b in fluid["scene"]["fluid_blocks"])
    ref = rho * g * depth
    t, p = s["time"], s[sensor]
    late = t >= 0.75 * t[-1]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t, p, lw=0.8, label="%s (slosh, raw, every step)" % sensor)
    ax.axhline(ref, color="k", ls="--", label=r"$\rho g H$ = %.1f Pa" % ref)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("gauge pressure [Pa]")
    ax.set_title("%s: mean over the last quarter %.1f Pa (%.2f %% of rho g H)"
                 % (os.path.basename(os.path.normpath(run)), p[late].mean(), 100 * p[late].mean() / ref))
    ax.set_ylim(0, 1.5 * ref)
    ax.legend(loc="lower right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    sr.draw_footer(fig, sr.run_cost_text(run))  # the build and the cost of the run drawn
    png = os.path.join(run, "sensor.png")
    fig.savefig(png, dpi=120)
    print("wrote", png)


if __name__ == "__main__":
    main()
