"""Fig. 4 inset analogue: grains in the 15-21 d window against L, with Eq. 3 shifted by 3 layers
(fitted), and the peak of mean |Q| for comparison.

usage: fig4_levitation.py SWEEP_DIR OUT_DIR
"""
import sys

import numpy as np

from common import by_group, eq3, find_fit, fits, plt, points, save, series


def main():
    sweep, out = sys.argv[1], sys.argv[2]
    groups = {k: v for k, v in by_group(points(sweep)).items() if k[1:3] == ("share", "immediate")}
    all_fits = fits(sweep)
    fig, ax = plt.subplots(figsize=(7, 5))
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(groups)))
    for color, (key, pts) in zip(colors, sorted(groups.items())):
        layers, mean, se = series(pts, "levitated")
        ax.errorbar(layers, mean, se, fmt="o", ms=4, color=color, capsize=2,
                    label=f"Q*={key[0]:g}")
        fit = find_fit(all_fits, key, "levitated", shift=3.0)
        if fit and fit["converged"]:
            grid = np.linspace(layers.min(), layers.max(), 300)
            ax.plot(grid, eq3(fit, grid), "--", color=color, lw=1)
    ax.set_yscale("symlog", linthresh=0.1)
    ax.set_xlabel("bed depth L (layers)")
    ax.set_ylabel("grains with 15 <= z < 21 d")
    ax.set_title("levitated grains; dashed: Eq. 3 shifted by 3 layers (fitted)")
    ax.legend(fontsize=7, ncol=2)
    save(fig, out, "fig4_levitated.png")


if __name__ == "__main__":
    main()
