#!/usr/bin/python3
"""Free-surface pictures of a run: the fluid particles coloured by pressure, the wall particles
in black, in the tank frame, from the HDF5 snapshots of `slosh run`.

    /usr/bin/python3 scripts/snapshots.py RUN_FOLDER T [T ...] [--out DIR] [--xlim X0 X1] [--ylim Y0 Y1]

For each time T, the snapshot nearest to it is drawn into DIR (default RUN_FOLDER) as
snapshot_T.png. Uses Debian's python3 (numpy, matplotlib, h5py)."""
import argparse
import glob
import os

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def snapshot_png(run_dir, t, xlim, ylim, png, title):
    files = sorted(glob.glob(os.path.join(run_dir, "snapshots", "fluid_*.h5")))
    if not files:
        return False
    import h5py
    times = []
    for f in files:
        with h5py.File(f, "r") as h:
            times.append(float(h["time"][0]))
    i = int(np.argmin(np.abs(np.array(times) - t)))
    with h5py.File(files[i], "r") as h:
        pos, kind, pr = h["position"][:], h["kind"][:], h["pressure"][:]
        tt = float(h["time"][0])
    fig, ax = plt.subplots(figsize=(8, 4.5))
    m = kind == 0
    sc = ax.scatter(pos[m, 0], pos[m, 1], c=pr[m], s=1.5, cmap="viridis", vmin=0, vmax=max(1.0, np.percentile(pr[m], 99)))
    ax.scatter(pos[kind == 1, 0], pos[kind == 1, 1], c="k", s=0.5)
    ax.set_aspect("equal")
    if xlim:
        ax.set_xlim(*xlim)
    if ylim:
        ax.set_ylim(*ylim)
    ax.set_title("%s, t = %.3f s" % (title, tt))
    fig.colorbar(sc, ax=ax, label="pressure [Pa]")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("times", type=float, nargs="+")
    ap.add_argument("--out")
    ap.add_argument("--xlim", type=float, nargs=2)
    ap.add_argument("--ylim", type=float, nargs=2)
    ap.add_argument("--title", default=None)
    a = ap.parse_args()
    out = a.out or a.run
    os.makedirs(out, exist_ok=True)
    for t in a.times:
        png = os.path.join(out, "snapshot_%.3f.png" % t)
        if not snapshot_png(a.run, t, a.xlim, a.ylim, png, a.title or os.path.basename(os.path.normpath(a.run))):
            raise SystemExit("snapshots.py: no snapshots in %s/snapshots" % a.run)
        print(png)


if __name__ == "__main__":
    main()
