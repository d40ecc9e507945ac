"""Measured verdicts for the paper's claims C1-C8 (physics.md) from a reproduce.sh study directory.
Writes OUT_DIR/claims.md (the tables of docs/reproduction.md) and OUT_DIR/claims.json.

usage: claims.py STUDY_DIR OUT_DIR
"""
import json
import os
import sys

import numpy as np

from common import RANDOM_CLOSE, RANDOM_LOOSE, by_group, find_fit, fits, metric, points


def pm(m, s, digits=3):
    return f"{m:.{digits}g} ± {s:.2g}"


def c1(long_runs, qmap):
    rows, ok = [], True
    for p in sorted(points(long_runs), key=lambda p: (p["at"]["levitation_charge"], p["at"]["layers"])):
        d, ds = metric(p, "plateau_drift")
        q, qs = metric(p, "mean_abs_charge")
        flat = abs(d) < max(3 * ds, 0.05 * q)
        ok &= flat
        rows.append(f"Q*={p['at']['levitation_charge']:g}, L={p['at']['layers']:.1f}, "
                    f"{p['metrics'].get('plateau_drift', {}).get('samples', 0)} frames after warm-up: "
                    f"|Q| {pm(q, qs)}, "
                    "second-half minus first-half "
                    f"{pm(d, ds)} ({100 * d / q:+.1f} %)")
    # The shorter depth-sweep runs: how far from a plateau each Q* still is.
    for key, pts in sorted(by_group(points(qmap)).items()):
        rel = [(metric(p, "plateau_drift")[0] / metric(p, "mean_abs_charge")[0], p["at"]["layers"])
               for p in pts]
        worst = max(rel, key=lambda r: abs(r[0]))
        rows.append(f"(shorter depth-sweep runs) Q*={key[0]:g} {key[1]}: largest drift {100 * worst[0]:+.1f} % "
                    f"of |Q| (at L={worst[1]:g})")
    return ok, rows


def c2(paper):
    rows, ok = [], True
    for p in sorted(points(paper), key=lambda p: p["at"]["layers"]):
        e, es = metric(p, "charged_height_excess")
        r, rs = metric(p, "charge_height_corr")
        ok &= e > 3 * es and e > 0
        rows.append(f"L={p['at']['layers']:.1f}: most charged tenth sits {pm(e, es)} d above the "
                    f"mean height; corr(z, |Q|) = {pm(r, rs, 2)}")
    return ok, rows


def peak_text(fit):
    top = max(fit["layers"])
    if not fit["peak"] or fit["peak"] > top:
        return f"none within L <= {top:g}"
    return f"{fit['peak']:.2f} ± {fit['peak_stderr']:.2g}"


def peak_of(pts, name):
    layers = np.array([p["at"]["layers"] for p in pts])
    m, s = np.array([metric(p, name) for p in pts]).T
    k = int(np.nanargmax(m))
    # An interior peak: the maximum is not at either end and both ends lie > 3 se below it.
    interior = 0 < k < len(m) - 1 and all(m[k] - m[j] > 3 * np.hypot(s[k], s[j]) for j in (0, -1))
    return layers[k], m[k], s[k], interior, layers


def c3(qmap):
    rows, found = [], []
    all_fits = fits(qmap)
    for key, pts in sorted(by_group(points(qmap)).items()):
        lk, mk, sk, interior, layers = peak_of(pts, "mean_abs_charge")
        fit = find_fit(all_fits, key, "mean_abs_charge")
        fit7 = find_fit(all_fits, key, "mean_abs_charge", fit_eps=False)
        fit_txt = ""
        if fit:
            pk = peak_text(fit)
            fit_txt = (f"; Eq. 3 fit: ε = {pm(fit['eps']['value'], fit['eps']['stderr'])}, "
                       f"β = {pm(fit['beta']['value'], fit['beta']['stderr'])}, "
                       f"α = {pm(fit['alpha']['value'], fit['alpha']['stderr'])}, "
                       f"peak L = {pk}, χ²/dof = {fit['chi2_per_dof']:.3g}")
        if fit7:
            fit_txt += f"; with ε = 0.7 held: χ²/dof = {fit7['chi2_per_dof']:.3g}"
        if interior:
            found.append((key[0], lk))
        rows.append(f"Q*={key[0]:g} {key[1]}: max |Q| = {pm(mk, sk)} at L = {lk:g} "
                    f"({'interior peak' if interior else 'no interior peak'} in L "
                    f"{layers.min():g}-{layers.max():g}){fit_txt}")
    near_paper = [f for f in found if 6 <= f[1] <= 12]
    return (True if near_paper else ("partial" if found else False)), rows


def per_qstar(qmap, judge):
    """Judges every Q* group: reproduced if all do, partly if some do."""
    rows, oks = [], []
    for key, pts in sorted(by_group(points(qmap)).items()):
        ok, text = judge(pts)
        oks.append(ok)
        rows.append(f"Q*={key[0]:g} {key[1]} ({'holds' if ok else 'fails'}): {text}")
    return (True if all(oks) else ("partial" if any(oks) else False)), rows


def c4(qmap):
    def judge(pts):
        pts = [p for p in pts if p["at"]["layers"] >= 3]
        tops = np.array([metric(p, "bed_top") for p in pts])
        text = "bed top (99 % of grains below) " + ", ".join(
            f"L={p['at']['layers']:g}: {t[0]:.1f}" for p, t in zip(pts, tops))
        return bool(np.all(np.abs(tops[:, 0] - 13.5) < 2.0)), text

    return per_qstar(qmap, judge)


def c5(qmap):
    def judge(pts):
        ok, parts = True, []
        for p in pts:
            f, fs = metric(p, "phi_max")
            deep = p["at"]["layers"] >= 11
            good = (RANDOM_LOOSE - 3 * fs <= f <= RANDOM_CLOSE + 3 * fs) if deep else f < 0.5
            ok &= good
            parts.append(f"L={p['at']['layers']:g}{'' if good else ' (x)'}: φmax {pm(f, fs, 2)}, "
                         f"{metric(p, 'effective_layers')[0]:.1f} layers in box")
        return ok, "; ".join(parts)

    return per_qstar(qmap, judge)


def c6(qmap):
    rows, ok_any = [], False
    all_fits = fits(qmap)
    for key, pts in sorted(by_group(points(qmap)).items()):
        lq = peak_of(pts, "mean_abs_charge")
        ll = peak_of(pts, "levitated")
        fit = find_fit(all_fits, key, "levitated", shift=3.0)
        fit_txt = ""
        if fit:
            fit_txt = (f"; Eq. 3 shifted by 3 layers: χ²/dof = {fit['chi2_per_dof']:.3g}, "
                       f"peak L = {peak_text(fit)}")
        shift = ll[0] - lq[0]
        ok_any |= ll[3] and 1.5 <= shift <= 4.5 and fit is not None and fit["chi2_per_dof"] < 3
        rows.append(f"Q*={key[0]:g} {key[1]}: levitated max {pm(ll[1], ll[2])} at L = {ll[0]:g} "
                    f"({'interior' if ll[3] else 'not interior'}); |Q| max at L = {lq[0]:g}; "
                    f"shift {shift:+g} layers{fit_txt}")
    return ok_any, rows


def compare(sweep, label_of, reference, names):
    """z-scores of each variant against the reference at every L."""
    rows, failed = [], set()
    pts = points(sweep)
    for layers in sorted({p["at"]["layers"] for p in pts}):
        at_l = [p for p in pts if p["at"]["layers"] == layers]
        ref = next(p for p in at_l if label_of(p) == reference)
        for p in at_l:
            if p is ref:
                continue
            parts = []
            for name, per_area in names:
                a, sa = metric(ref, name)
                b, sb = metric(p, name)
                if per_area:
                    a, sa = a * 64 / ref["at"]["box"] ** 2, sa * 64 / ref["at"]["box"] ** 2
                    b, sb = b * 64 / p["at"]["box"] ** 2, sb * 64 / p["at"]["box"] ** 2
                zs = (b - a) / max(np.hypot(sa, sb), 1e-12)
                rel = (b - a) / a if a else np.nan
                if abs(rel) > 0.05 and abs(zs) > 3:
                    failed.add(name)
                parts.append(f"{name} {pm(b, sb)} vs {pm(a, sa)} ({100 * rel:+.1f} %, z = {zs:+.1f})")
            rows.append(f"L={layers:g}, {label_of(p)} vs {reference}: " + "; ".join(parts))
    rows.append("disagreeing (> 5 % and > 3 sigma): " + (", ".join(sorted(failed)) or "none"))
    ok = True if not failed else (False if "mean_abs_charge" in failed else "partial")
    return ok, rows


NAMES = [("mean_abs_charge", False), ("levitated", True), ("phi_max", False), ("bed_top", False)]


def verdict(ok):
    return {True: "reproduced", False: "not reproduced", "partial": "partly reproduced"}[ok]


def main():
    study, out = sys.argv[1], sys.argv[2]
    sub = lambda name: os.path.join(study, name)  # noqa: E731
    results = {
        "C1 steady plateau": c1(sub("long"), sub("qmap")),
        "C2 most charged near the top": c2(sub("paper")),
        "C3 mean |Q| peaks at intermediate L": c3(sub("qmap")),
        "C4 bed extends to ~13-14 d for any L": c4(sub("qmap")),
        "C5 solid bottom for L >= 11, fluid below": c5(sub("qmap")),
        "C6 levitated count = Eq. 3 shifted by 3": c6(sub("qmap")),
        "C7 8x8, 11x11, 13x13 agree": compare(sub("boxes"), lambda p: f"box {p['at']['box']:g}",
                                              "box 8", NAMES),
        "C8 walls and periodic agree": compare(sub("walls"), lambda p: p["at"]["sides"], "periodic",
                                               NAMES),
    }
    os.makedirs(out, exist_ok=True)
    lines = ["| claim | verdict |", "|---|---|"]
    lines += [f"| {name} | {verdict(ok)} |" for name, (ok, _) in results.items()]
    for name, (ok, rows) in results.items():
        lines += ["", f"### {name}: {verdict(ok)}", ""] + [f"- {r}" for r in rows]
    with open(os.path.join(out, "claims.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(out, "claims.json"), "w") as f:
        json.dump({k: {"verdict": verdict(ok), "measurements": rows}
                   for k, (ok, rows) in results.items()}, f, indent=1)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
