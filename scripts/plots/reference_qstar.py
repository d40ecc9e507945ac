"""Prints the reference field of a depth sweep: the Q* whose mean |Q| peaks closest to the paper's
9 layers, among those with a significant interior peak (else the one whose maximum lies closest).

usage: reference_qstar.py QMAP_DIR
"""
import sys

from common import by_group, peak_of, points

PAPER_PEAK = 9.0


def reference(qmap):
    best = None
    for key, pts in sorted(by_group(points(qmap)).items()):
        if key[1] != "share" or key[2] != "immediate":
            continue
        peak = peak_of(pts, "mean_abs_charge")
        rank = (not peak["interior"], abs(peak["layers"] - PAPER_PEAK), key[0])
        if best is None or rank < best[0]:
            best = (rank, key[0])
    return best[1]


if __name__ == "__main__":
    print(f"{reference(sys.argv[1]):g}")
