"""Fig. 2c analogue: solids fraction against height for each L (one Q*), random loose and close
packing marked; solid lines for L >= 11, dotted below, as in the paper.

usage: fig2c_profiles.py SWEEP_DIR OUT_DIR QSTAR
"""
import sys

import numpy as np

from common import RANDOM_CLOSE, RANDOM_LOOSE, by_group, plt, points, save


def main():
    sweep, out, qstar = sys.argv[1], sys.argv[2], float(sys.argv[3])
    groups = by_group(points(sweep))
    key = next(k for k in groups if k[0] == qstar and k[1:3] == ("share", "immediate"))
    pts = groups[key]
    fig, ax = plt.subplots(figsize=(7, 5))
    colors = plt.cm.plasma(np.linspace(0, 0.9, len(pts)))
    for color, p in zip(colors, pts):
        phi = p["profiles"]["phi"]
        z = (np.arange(len(phi["mean"])) + 0.5) * phi["slice"]
        style = "-" if p["at"]["layers"] >= 11 else ":"
        ax.plot(z, phi["mean"], style, color=color, label=f"L={p['at']['layers']:g}")
    ax.axhline(RANDOM_LOOSE, color="k", lw=0.8, ls="--")
    ax.axhline(RANDOM_CLOSE, color="k", lw=0.8, ls="-.")
    ax.text(29, RANDOM_LOOSE + 0.005, "random loose 0.55", ha="right", fontsize=8)
    ax.text(29, RANDOM_CLOSE + 0.005, "random close 0.64", ha="right", fontsize=8)
    ax.set_xlim(0, 30)
    ax.set_xlabel("height z (d)")
    ax.set_ylabel("solids fraction φ")
    ax.set_title(f"solids fraction profiles, Q* = {qstar:g} (solid: L >= 11)")
    ax.legend(fontsize=7, ncol=2)
    save(fig, out, "fig2c_solids_fraction.png")


if __name__ == "__main__":
    main()
