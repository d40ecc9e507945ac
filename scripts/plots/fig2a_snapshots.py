"""Fig. 2a analogue: the final state of the paper's three beds, grains coloured by net charge.
Reads the extended XYZ snapshots `grainstorm sweep --snapshots` writes (one per L, first seed;
columns from the Properties header). Drawn up to z = 20 d; each title counts the grains above.

usage: fig2a_snapshots.py SWEEP_DIR OUT_DIR
"""
import glob
import os
import re
import sys

import numpy as np

from common import plt, save

ZMAX = 20.0  # d: the drawn height


def read_extxyz(path):
    with open(path) as f:
        n = int(f.readline())
        header = f.readline()
        props = re.search(r"Properties=(\S+)", header).group(1).split(":")
        cols, k = {}, 1  # column 0 is the species
        for name, _, width in zip(props[0::3], props[1::3], props[2::3]):
            if name != "species":
                cols[name] = (k - 1, int(width))
                k += int(width)
        data = np.loadtxt(f, usecols=range(1, k), ndmin=2)
    assert data.shape[0] == n
    return {name: data[:, i : i + w] for name, (i, w) in cols.items()}


def main():
    sweep, out = sys.argv[1], sys.argv[2]
    files = sorted(glob.glob(os.path.join(sweep, "snapshots", "*-s1.xyz")),
                   key=lambda p: float(re.search(r"-L([0-9.]+)-", p).group(1)))
    snaps = [read_extxyz(p) for p in files]
    qmax = max(np.percentile(np.abs(s["charge"]), 99) for s in snaps)
    fig = plt.figure(figsize=(3.9 * len(snaps) + 1.0, 6.6))
    for i, (path, s) in enumerate(zip(files, snaps)):
        ax = fig.add_subplot(1, len(snaps), i + 1, projection="3d")
        pos, q = s["pos"], s["charge"][:, 0]
        # grains lifted above the drawn height (a few, far above the bed) are counted, not drawn
        shown = pos[:, 2] <= ZMAX
        order = np.argsort(np.abs(q))  # most charged drawn last, on top
        order = order[shown[order]]
        sc = ax.scatter(pos[order, 0], pos[order, 1], pos[order, 2], c=q[order], cmap="coolwarm",
                        vmin=-qmax, vmax=qmax, s=12 * s["diameter"][order, 0] ** 2, depthshade=False)
        layers = float(re.search(r"-L([0-9.]+)-", path).group(1))
        above = int((~shown).sum())
        note = f"{above} above z = {ZMAX:g} d, not drawn" if above else "all drawn"
        ax.set_title(f"L = {layers:.1f} layers ({len(q)} grains)\n{note}", fontsize=11, pad=0)
        ax.set_xlim(0, 8)
        ax.set_ylim(0, 8)
        ax.set_zlim(0, ZMAX)
        ax.set_xticks([0, 4, 8])
        ax.set_yticks([0, 4, 8])
        ax.set_zticks(np.arange(0, ZMAX + 1, 5))
        ax.set_box_aspect((8, 8, ZMAX), zoom=0.95)
        ax.set_xlabel("x (d)", labelpad=2)
        ax.set_ylabel("y (d)", labelpad=2)
        ax.set_zlabel("z (d)", labelpad=8)
    fig.subplots_adjust(left=0.0, right=0.88, bottom=0.04, top=0.92, wspace=0.05)
    cax = fig.add_axes([0.9, 0.2, 0.015, 0.6])
    fig.colorbar(sc, cax=cax, label="net charge Q (q0); blue negative")
    save(fig, out, "fig2a_snapshots.png", pad=0.35)


if __name__ == "__main__":
    main()
