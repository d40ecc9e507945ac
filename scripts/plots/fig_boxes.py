"""C7 and C8: mean |Q|, levitated grains per 8 x 8 area and the bed top at fixed L for box sizes
8, 11, 13 (periodic) and for periodic sides against fixed walls (box 8).

usage: fig_boxes.py BOXES_SWEEP_DIR WALLS_SWEEP_DIR OUT_DIR
"""
import sys

import numpy as np

from common import metric, plt, points, save

PANELS = [("mean_abs_charge", "mean |Q| per grain (q0)", False),
          ("levitated", "levitated grains per 64 d²", True),
          ("bed_top", "bed top: 99 % of grains below (d)", False)]


def draw(axes, pts, label_of, order, offsets):
    """One row: a series per label (in the given order), each offset in L so the bars stay apart.
    Returns the legend handles in that order."""
    labels = sorted({label_of(p) for p in pts}, key=order)
    handles = []
    for k, label in enumerate(labels):
        mine = sorted((p for p in pts if label_of(p) == label), key=lambda p: p["at"]["layers"])
        layers = np.array([p["at"]["layers"] for p in mine]) + offsets[k]
        for ax, (name, _, per_area) in zip(axes, PANELS):
            m, s = np.array([metric(p, name) for p in mine]).T
            scale = np.array([64.0 / p["at"]["box"] ** 2 if per_area else 1.0 for p in mine])
            bars = ax.errorbar(layers, m * scale, s * scale, fmt="o", ms=5, capsize=3,
                               color=f"C{k}", label=label)
        handles.append(bars)
    return handles


def main():
    boxes, walls, out = sys.argv[1], sys.argv[2], sys.argv[3]
    fig = plt.figure(figsize=(14, 8.4), constrained_layout=True)
    rows = fig.subfigures(2, 1, hspace=0.04)
    sides_order = ["periodic", "walls"]
    specs = [
        (boxes, "C7: box size (periodic sides)", lambda p: f"box {p['at']['box']:g}",
         lambda label: float(label.split()[1]), [-0.2, 0.0, 0.2]),
        (walls, "C8: periodic sides vs fixed walls (box 8)", lambda p: p["at"]["sides"],
         lambda label: (sides_order.index(label) if label in sides_order else len(sides_order),
                        label), [-0.1, 0.1]),
    ]
    layers = [p["at"]["layers"] for spec in specs for p in points(spec[0])]
    xlim = (min(layers) - 0.8, max(layers) + 0.8)  # the same depth axis in both rows
    for row, (sweep, title, label_of, order, offsets) in zip(rows, specs):
        axes = row.subplots(1, 3)
        handles = draw(axes, points(sweep), label_of, order, offsets)
        for ax, (_, ylabel, _) in zip(axes, PANELS):
            ax.set_xlim(*xlim)
            ax.set_xlabel("bed depth L (layers)")
            ax.set_ylabel(ylabel)
            ax.grid(True, alpha=0.3)
        row.suptitle(title, x=0.01, ha="left", fontsize=12, fontweight="bold")
        row.legend(handles=handles, loc="upper right", ncol=len(handles), fontsize=9,
                   frameon=False, bbox_to_anchor=(0.995, 1.0))
    save(fig, out, "fig_c7_c8_boxes_walls.png")


if __name__ == "__main__":
    main()
