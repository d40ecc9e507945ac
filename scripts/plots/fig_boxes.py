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


def draw(axes, pts, label_of, offsets):
    labels = sorted({label_of(p) for p in pts})
    for k, label in enumerate(labels):
        mine = sorted((p for p in pts if label_of(p) == label), key=lambda p: p["at"]["layers"])
        layers = np.array([p["at"]["layers"] for p in mine]) + offsets[k]
        for ax, (name, _, per_area) in zip(axes, PANELS):
            m, s = np.array([metric(p, name) for p in mine]).T
            scale = np.array([64.0 / p["at"]["box"] ** 2 if per_area else 1.0 for p in mine])
            ax.errorbar(layers, m * scale, s * scale, fmt="o", capsize=3, label=label)


def main():
    boxes, walls, out = sys.argv[1], sys.argv[2], sys.argv[3]
    fig, axes = plt.subplots(2, 3, figsize=(14, 8))
    draw(axes[0], points(boxes), lambda p: f"box {p['at']['box']:g}", [-0.2, 0.0, 0.2])
    draw(axes[1], points(walls), lambda p: p["at"]["sides"], [-0.1, 0.1])
    for row, title in zip(axes, ["C7: box size (periodic)", "C8: periodic sides vs fixed walls"]):
        for ax, (_, ylabel, _) in zip(row, PANELS):
            ax.set_xlabel("bed depth L (layers)")
            ax.set_ylabel(ylabel)
            ax.legend(fontsize=8)
        row[1].set_title(title)
    save(fig, out, "fig_c7_c8_boxes_walls.png")


if __name__ == "__main__":
    main()
