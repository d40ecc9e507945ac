"""Fig. 2b analogue: mean |Q| per grain against L for each Q*, with Eq. 3 fits; and the collision
rate per unit floor area, the quantity Eq. 3 models directly.

usage: fig2b_charge.py QMAP_SWEEP_DIR OUT_DIR [ERASE_SWEEP_DIR]
"""
import sys

import numpy as np

from common import by_group, eq3, find_fit, fits, plt, points, save, series


def panel(ax, sweep_dir, name, ylabel, cmap=plt.cm.viridis, marker="o"):
    groups = by_group(points(sweep_dir))
    all_fits = fits(sweep_dir)
    colors = cmap(np.linspace(0.3, 0.9, len(groups)))
    for color, (key, pts) in zip(colors, sorted(groups.items())):
        layers, mean, se = series(pts, name)
        label = f"Q*={key[0]:g} {key[1]}"
        ax.errorbar(layers, mean, se, fmt=marker, ms=4, color=color, capsize=2, label=label)
        fit = find_fit(all_fits, key, name)
        if fit and fit["converged"]:
            grid = np.linspace(layers.min(), layers.max(), 300)
            ax.plot(grid, eq3(fit, grid), "--", color=color, lw=1)
    ax.set_xlabel("bed depth L (layers)")
    ax.set_ylabel(ylabel)


def main():
    qmap, out = sys.argv[1], sys.argv[2]
    fig, axes = plt.subplots(1, 3, figsize=(19, 5))
    panel(axes[0], qmap, "mean_abs_charge", "mean |Q| per grain (q0)")
    if len(sys.argv) > 3:
        panel(axes[0], sys.argv[3], "mean_abs_charge", "mean |Q| per grain (q0)", plt.cm.Reds, "s")
    axes[0].set_yscale("log")
    axes[0].legend(fontsize=7, ncol=2)
    axes[0].set_title("mean charge per grain; dashed: Eq. 3 fits (ε free)")
    panel(axes[1], qmap, "collisions_per_area", "collisions per unit area and time")
    axes[1].set_title("collision rate per floor area (the R of Eq. 1-3)")
    axes[1].legend(fontsize=7, ncol=2)
    panel(axes[2], qmap, "effective_layers", "layers in the box (N minus waiting grains)")
    grid = [0, 20]
    axes[2].plot(grid, grid, "k:", lw=0.8, label="all N grains in the box")
    axes[2].set_title("grains removed at Q* wait while the floor is covered")
    axes[2].legend(fontsize=7, ncol=2)
    save(fig, out, "fig2b_charge_vs_depth.png")


if __name__ == "__main__":
    main()
