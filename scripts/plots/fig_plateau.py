"""C1: mean |Q| per grain against time for the paper beds (first seed, each Q*), warm-up marked.

usage: fig_plateau.py SWEEP_DIR OUT_DIR
"""
import glob
import os
import re
import sys

import numpy as np

from common import load_json, plt, save


def main():
    sweep, out = sys.argv[1], sys.argv[2]
    base = load_json(os.path.join(sweep, "sweep.json"))["base"]
    dt_warm = None
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for path in sorted(glob.glob(os.path.join(sweep, "series", "*-s1.csv"))):
        d = np.atleast_1d(np.genfromtxt(path, delimiter=",", names=True))
        layers = float(re.search(r"-L([0-9.]+)-", path).group(1))
        qstar = float(re.search(r"-Q([0-9.e+]+)-", path).group(1))
        ax.plot(d["time"], d["mean_abs_charge"], lw=1, label=f"L={layers:.1f}, Q*={qstar:g}")
        dt_warm = d["time"][-1] * base["run"]["warmup_steps"] / base["run"]["steps"]
    if dt_warm:
        ax.axvline(dt_warm, color="k", lw=0.8, ls="--", label="end of warm-up")
    ax.set_xlabel("time (sqrt(d/g))")
    ax.set_ylabel("mean |Q| per grain (q0)")
    ax.set_title("approach to the steady state")
    ax.legend(fontsize=8)
    save(fig, out, "fig_c1_plateau.png")


if __name__ == "__main__":
    main()
