"""Fig. 2b analogue: mean |Q| per grain against L for each Q* (the paper's model: share, immediate
re-entry) with Eq. 3 fits, and for comparison the erase rule and re-entry that waits; the collision
rate per unit floor area, the quantity Eq. 3 models directly; and the layers actually in the box.

usage: fig2b_charge.py QMAP_SWEEP_DIR OUT_DIR [ERASE_SWEEP_DIR [WAIT_SWEEP_DIR]]
"""
import sys

import numpy as np

from common import by_group, eq3, find_fit, fits, plt, points, save, series


def panel(ax, sweep_dir, name, cmap=plt.cm.viridis, marker="o", fit=True):
    groups = by_group(points(sweep_dir))
    all_fits = fits(sweep_dir)
    colors = cmap(np.linspace(0.25, 0.95, len(groups)))
    for color, (key, pts) in zip(colors, sorted(groups.items())):
        layers, mean, se = series(pts, name)
        label = f"Q*={key[0]:g}" + ("" if key[1:3] == ("share", "immediate") else f" {key[1]}, {key[2]}")
        ax.errorbar(layers, mean, se, fmt=marker, ms=4, color=color, capsize=2, label=label)
        f = find_fit(all_fits, key, name) if fit else None
        if f and f["converged"]:
            grid = np.linspace(layers.min(), layers.max(), 300)
            ax.plot(grid, eq3(f, grid), "--", color=color, lw=1)
    ax.set_xlabel("bed depth L (layers)")


def main():
    qmap, out = sys.argv[1], sys.argv[2]
    erase = sys.argv[3] if len(sys.argv) > 3 else None
    wait = sys.argv[4] if len(sys.argv) > 4 else None
    fig, axes = plt.subplots(1, 3, figsize=(19, 5.5))
    panel(axes[0], qmap, "mean_abs_charge")
    if erase:
        panel(axes[0], erase, "mean_abs_charge", plt.cm.Reds, "s")
    if wait:
        panel(axes[0], wait, "mean_abs_charge", plt.cm.Greys, "^", fit=False)
    axes[0].set_yscale("log")
    axes[0].set_ylabel("mean |Q| per grain (q0)")
    axes[0].legend(fontsize=7, ncol=2)
    axes[0].set_title("mean charge per grain; dashed: Eq. 3 fits (ε free)")
    panel(axes[1], qmap, "collisions_per_area", fit=False)
    axes[1].set_ylabel("collisions per unit area and time")
    axes[1].set_title("collision rate per floor area (the R of Eq. 1-3)")
    axes[1].legend(fontsize=7, ncol=2)
    if wait:
        panel(axes[2], wait, "effective_layers", plt.cm.Greys, "^", fit=False)
    axes[2].plot([0, 20], [0, 20], "k:", lw=0.8, label="immediate re-entry: all N grains")
    axes[2].set_ylabel("layers in the box")
    axes[2].set_title("removed grains that wait for a free floor spot leave the bed shallow")
    axes[2].legend(fontsize=7)
    save(fig, out, "fig2b_charge_vs_depth.png")


if __name__ == "__main__":
    main()
