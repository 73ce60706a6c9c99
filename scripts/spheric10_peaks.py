#!/usr/bin/python3
"""The first four S1 impact peaks of a SPHERIC 10 lateral-water run against the experiment.

    /usr/bin/python3 scripts/spheric10_peaks.py RUN_FOLDER [RUN_FOLDER ...] [--filter-ms 1.0]

For each run folder (the output of `slosh run cases/spheric10_lateral_water*.json`) prints a
markdown table: in each impact window the raw peak of S1 (as written, every step) and the peak
of S1 after a centred running mean over --filter-ms milliseconds, with their times, against
the mean +- standard deviation of 100 repeats and the released run's peak times
(cases/data/spheric10/README.md). The raw sensor of an MPS run jumps between zero (a particle
flagged free surface) and several kPa within a tenth of a millisecond during an impact, so the
raw peak is a maximum of noise; the filtered one is closer to what a sensor of finite response
records. The windows: 1.9-3.2, 3.5-4.9, 5.1-6.5 and 6.7-8.1 s.

Uses Debian's python3 (numpy)."""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import slosh_runs as sr  # noqa: E402

MEASURED = [(3710, 730, 2.375), (4820, 1500, 4.067), (4690, 1710, 5.672), (4640, 1320, 7.303)]
WINDOWS = [(1.9, 3.2), (3.5, 4.9), (5.1, 6.5), (6.7, 8.1)]


def read(run):
    se = sr.read_series(os.path.join(run, "sensors.csv"))
    return se["time"], se["S1"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--filter-ms", type=float, default=1.0)
    a = ap.parse_args()
    for run in a.runs:
        t, p = read(run)
        pf = sr.running_mean(t, p, 1e-3 * a.filter_ms)
        l0 = ""
        cfg = os.path.join(run, "config.json")
        if os.path.exists(cfg):
            with open(cfg) as f:
                c = json.load(f)
            for m in c.get("modules", []):
                if "particle_spacing" in m:
                    l0 = " (l0 = %g mm)" % (1000 * m["particle_spacing"])
        print("%s%s, S1, until %.3f s; filter: %.1f ms running mean\n" % (run, l0, t[-1], a.filter_ms))
        print("| impact | measured [mbar] | released run [s] | raw peak [mbar] (t [s]) | filtered peak [mbar] (t [s]) | filtered vs mean |")
        print("|---|---|---|---|---|---|")
        for k, ((m, s, tm), (t0, t1)) in enumerate(zip(MEASURED, WINDOWS)):
            w = (t >= t0) & (t <= t1)
            if not w.any() or t[-1] < t1:
                print("| %d | %.1f +- %.1f | %.3f | not reached | | |" % (k + 1, m / 100, s / 100, tm))
                continue
            i = np.argmax(np.where(w, p, -np.inf))
            j = np.argmax(np.where(w, pf, -np.inf))
            print("| %d | %.1f +- %.1f | %.3f | %.1f (%.3f) | %.1f (%.3f) | %+.1f std |" % (
                k + 1, m / 100, s / 100, tm, p[i] / 100, t[i], pf[j] / 100, t[j], (pf[j] - m) / s))
        print()


if __name__ == "__main__":
    main()
