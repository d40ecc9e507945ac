"""Fig. 2a analogue: the final state of the paper's three beds, grains coloured by net charge.
Reads the extended XYZ snapshots `grainstorm sweep --snapshots` writes (one per L, first seed).

usage: fig2a_snapshots.py SWEEP_DIR OUT_DIR
"""
import glob
import os
import re
import sys

import numpy as np

from common import plt, save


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
    fig = plt.figure(figsize=(4.5 * len(snaps), 6))
    for i, (path, s) in enumerate(zip(files, snaps)):
        ax = fig.add_subplot(1, len(snaps), i + 1, projection="3d")
        pos, q = s["pos"], s["charge"][:, 0]
        order = np.argsort(np.abs(q))  # most charged drawn last, on top
        sc = ax.scatter(pos[order, 0], pos[order, 1], pos[order, 2], c=q[order], cmap="coolwarm",
                        vmin=-qmax, vmax=qmax, s=12 * s["diameter"][order, 0] ** 2, depthshade=False)
        layers = re.search(r"-L([0-9.]+)-", path).group(1)
        ax.set_title(f"L = {float(layers):.1f} layers ({len(q)} grains)")
        ax.set_zlim(0, 20)
        ax.set_box_aspect((8, 8, 20))
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.set_zlabel("z (d)")
    fig.colorbar(sc, ax=fig.axes, shrink=0.6, label="net charge Q (q0); blue negative")
    save(fig, out, "fig2a_snapshots.png")


if __name__ == "__main__":
    main()
