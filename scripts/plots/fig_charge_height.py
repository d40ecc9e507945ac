"""C2: where the charge sits: mean |Q| and mean Q of the grains in each 1 d slice against height,
with the solids fraction, for the paper beds.

usage: fig_charge_height.py SWEEP_DIR OUT_DIR
"""
import sys

import numpy as np

from common import plt, points, save


def main():
    sweep, out = sys.argv[1], sys.argv[2]
    pts = sorted(points(sweep), key=lambda p: p["at"]["layers"])
    fig, axes = plt.subplots(1, len(pts), figsize=(4.2 * len(pts), 4.5), sharey=True)
    for ax, p in zip(np.atleast_1d(axes), pts):
        prof = p["profiles"]
        z = (np.arange(len(prof["abs_charge_z"]["mean"])) + 0.5) * prof["abs_charge_z"]["slice"]
        phi = np.array(prof["phi"]["mean"])
        shown = phi > 1e-3
        ax.plot(np.array(prof["abs_charge_z"]["mean"])[shown], z[shown], "r-", label="mean |Q|")
        ax.plot(np.array(prof["charge_z"]["mean"])[shown], z[shown], "b--", label="mean Q")
        twin = ax.twiny()
        twin.plot(phi, z, "k:", label="φ")
        twin.set_xlabel("solids fraction φ (dotted)")
        ax.set_title(f"L = {p['at']['layers']:.1f}, Q* = {p['at']['levitation_charge']:g}")
        ax.set_xlabel("charge per grain in slice (q0)")
        ax.axvline(0, color="gray", lw=0.5)
    np.atleast_1d(axes)[0].set_ylabel("height z (d)")
    np.atleast_1d(axes)[0].legend(fontsize=8, loc="upper left")
    save(fig, out, "fig_c2_charge_vs_height.png")


if __name__ == "__main__":
    main()
