"""Shared loading and styling for the reproduction figures (inputs: `grainstorm sweep` outputs)."""
import json
import os

import matplotlib

matplotlib.use("Agg")  # files only; no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

RANDOM_LOOSE = 0.55
RANDOM_CLOSE = 0.64


def load_json(path):
    with open(path) as f:
        return json.load(f)


def points(sweep_dir):
    return load_json(os.path.join(sweep_dir, "points.json"))


def fits(sweep_dir):
    return load_json(os.path.join(sweep_dir, "fits.json"))


def metric(point, name):
    m = point["metrics"].get(name)
    return (m["mean"], m["stderr"]) if m else (np.nan, np.nan)


def group_key(at):
    return (at["levitation_charge"], at["rule"], at.get("reentry", "immediate"), at["box"], at["sides"])


def by_group(pts):
    """Points grouped by everything but L, each group sorted by L."""
    groups = {}
    for p in pts:
        groups.setdefault(group_key(p["at"]), []).append(p)
    for g in groups.values():
        g.sort(key=lambda p: p["at"]["layers"])
    return groups


def on_plateau(p, tolerance=0.05):
    """C1 for one point: every run ended on its plateau, or the halves of its measured part differ
    by less than 3 sigma or the tolerance."""
    if p.get("runs_on_plateau", 0) == p["runs"]:
        return True
    d, ds = metric(p, "plateau_drift")
    q, _ = metric(p, "mean_abs_charge")
    return abs(d) < max(3 * ds, tolerance * abs(q))


def usable(pts):
    """The points C3-C6 are judged on (on their plateau), and those left out."""
    kept = [p for p in pts if on_plateau(p)]
    return kept, [p for p in pts if not on_plateau(p)]


def peak_of(pts, name):
    """The maximum of a metric over L; interior: not at either end, and both ends lie more than
    3 sigma (combined) below it."""
    layers = np.array([p["at"]["layers"] for p in pts])
    m, s = np.array([metric(p, name) for p in pts]).T
    k = int(np.nanargmax(m))
    interior = 0 < k < len(m) - 1 and all(m[k] - m[j] > 3 * np.hypot(s[k], s[j]) for j in (0, -1))
    return {"layers": layers[k], "mean": m[k], "stderr": s[k], "interior": bool(interior),
            "all_layers": layers, "k": k}


def vertex(pts, k):
    """The vertex of the parabola through the maximum and its neighbours, in layers."""
    layers = [p["at"]["layers"] for p in pts[k - 1 : k + 2]]
    values = [metric(p, "mean_abs_charge")[0] for p in pts[k - 1 : k + 2]]
    a, b, _ = np.polyfit(layers, values, 2)
    return -b / (2 * a) if a < 0 else layers[1]


def series(pts, name):
    layers = np.array([p["at"]["layers"] for p in pts])
    mean, se = np.array([metric(p, name) for p in pts]).T
    return layers, mean, se


def find_fit(all_fits, key, name, fit_eps=True, shift=0.0):
    for f in all_fits:
        g = f["group"]
        if (
            group_key(g) == key
            and f["metric"] == name
            and f["fit_eps"] == fit_eps
            and f["shift"] == shift
        ):
            return f
    return None


def eq3(fit, layers):
    a, b, e = fit["alpha"]["value"], fit["beta"]["value"], fit["eps"]["value"]
    x = np.asarray(layers, dtype=float) - fit["shift"]
    u = np.power(e, 2 * np.clip(x, 0, None)) - b
    return np.where((x > 0) & (u > 0), a * np.power(np.clip(x, 0, None), 1.5) * np.sqrt(np.clip(u, 0, None)), 0.0)


def save(fig, out_dir, name, pad=0.1):
    """Writes OUT_DIR/NAME at 130 dpi, cropped to the drawn artists with a margin of pad inches
    (3-d axes need more: their axis labels lie partly outside the box the crop measures)."""
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, name)
    fig.savefig(path, dpi=130, bbox_inches="tight", pad_inches=pad)
    plt.close(fig)
    print("wrote", path)
