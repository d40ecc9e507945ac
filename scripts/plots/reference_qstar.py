"""Prints the reference field of a depth sweep: the Q* whose mean |Q| peaks closest to the paper's
9 layers, among those with a significant interior peak (else the one whose maximum lies closest).
The depth of an interior peak is the vertex of the parabola through the maximum and its
neighbours, so that two fields whose maxima sit on grid points either side of 9 are told apart.

usage: reference_qstar.py QMAP_DIR
"""
import sys

from common import by_group, peak_of, points, usable, vertex

PAPER_PEAK = 9.0


def reference(qmap):
    best = None
    for key, pts in sorted(by_group(points(qmap)).items()):
        if key[1] != "share" or key[2] != "immediate":
            continue
        kept, _ = usable(pts)
        peak = peak_of(kept, "mean_abs_charge")
        depth = vertex(kept, peak["k"]) if peak["interior"] else peak["layers"]
        rank = (not peak["interior"], abs(depth - PAPER_PEAK), key[0])
        if best is None or rank < best[0]:
            best = (rank, key[0])
    return best[1]


if __name__ == "__main__":
    print(f"{reference(sys.argv[1]):g}")
