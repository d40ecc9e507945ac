"""The (L, Q*) map of mean |Q| per grain: each field's row scaled to its own maximum, the maximum
marked (a star where it is an interior peak, both ends more than 3 sigma below it; a circle where it
lies at an end), points off their plateau crossed out, the row's largest |Q| written beside it.

usage: fig_qmap.py QMAP_SWEEP_DIR OUT_DIR
"""
import sys

import numpy as np

from common import by_group, metric, on_plateau, peak_of, plt, points, save


def rows(qmap):
    """(Q*, points sorted by L) for the paper's model (share, immediate re-entry), by Q*."""
    groups = by_group(points(qmap))
    keys = sorted(k for k in groups if k[1] == "share" and k[2] == "immediate")
    return [(k[0], groups[k]) for k in keys]


def main():
    qmap, out = sys.argv[1], sys.argv[2]
    table = rows(qmap)
    layers = sorted({p["at"]["layers"] for _, pts in table for p in pts})
    grid = np.full((len(table), len(layers)), np.nan)
    fig, ax = plt.subplots(figsize=(11, 0.45 * len(table) + 2.5))
    notes = []
    for r, (qstar, pts) in enumerate(table):
        means = np.array([metric(p, "mean_abs_charge")[0] for p in pts])
        for p, m in zip(pts, means):
            c = layers.index(p["at"]["layers"])
            grid[r, c] = m / np.nanmax(means)
            if not on_plateau(p):
                ax.plot(c, r, "x", color="k", ms=7, mew=1.2)
        peak = peak_of(pts, "mean_abs_charge")
        c = layers.index(peak["layers"])
        ax.plot(c, r, "*" if peak["interior"] else "o", ms=14 if peak["interior"] else 9,
                mfc="white" if peak["interior"] else "none", mec="k", mew=1.2)
        notes.append(f"max {peak['mean']:.3g} ± {peak['stderr']:.2g} at L = {peak['layers']:g}")
    image = ax.imshow(grid, aspect="auto", origin="lower", cmap="magma", vmin=0, vmax=1)
    ax.set_xticks(range(len(layers)), [f"{x:g}" for x in layers], fontsize=8)
    ax.set_yticks(range(len(table)), [f"{q:g}" for q, _ in table])
    ax.set_xlabel("bed depth L (layers)")
    ax.set_ylabel("levitation charge Q*")
    right = ax.twinx()
    right.set_ylim(ax.get_ylim())
    right.set_yticks(range(len(table)), notes, fontsize=8)
    fig.colorbar(image, ax=ax, pad=0.22, label="mean |Q| / the row's maximum")
    ax.set_title("mean |Q| per grain over (L, Q*); ☆ interior peak (> 3σ above both ends), "
                 "○ maximum at an end, × not on its plateau", fontsize=9)
    save(fig, out, "fig_qmap.png")


if __name__ == "__main__":
    main()
