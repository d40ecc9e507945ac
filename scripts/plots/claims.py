"""Measured verdicts for the paper's claims C1-C8 (physics.md) from a reproduce.sh study directory,
under the paper's model (share, immediate re-entry). Writes OUT_DIR/claims.md (the tables of
docs/reproduction.md) and OUT_DIR/claims.json.

The depth-sweep claims C3-C6 are judged only on points on their plateau (C1); the points left out
are counted. The paper gives no field, so each is judged at every Q*, and the verdict is the one at
the reference field Q*_ref (reference_qstar.py: the Q* whose |Q| peaks closest to 9 layers), with
the Q* at which the claim holds listed.

usage: claims.py STUDY_DIR OUT_DIR
"""
import json
import os
import sys

import numpy as np

from common import (RANDOM_CLOSE, RANDOM_LOOSE, by_group, find_fit, fits, metric, on_plateau,
                    peak_of, points, usable, vertex)
from reference_qstar import reference


def pm(m, s, digits=3):
    return f"{m:.{digits}g} ± {s:.2g}"


def model_groups(sweep):
    """(key, points) of the paper's model by Q*."""
    groups = by_group(points(sweep))
    return [(k, groups[k]) for k in sorted(groups) if k[1:3] == ("share", "immediate")]


def c1(long_runs, qmap):
    rows, ok = [], True
    for p in sorted(points(long_runs), key=lambda p: (p["at"]["levitation_charge"], p["at"]["layers"])):
        d, ds = metric(p, "plateau_drift")
        q, qs = metric(p, "mean_abs_charge")
        flat = abs(d) < max(3 * ds, 0.05 * q)
        ok &= flat
        rows.append(f"long run, Q* = {p['at']['levitation_charge']:g}, L = {p['at']['layers']:.1f}, "
                    f"{p['metrics']['plateau_drift']['samples']} frames measured: |Q| {pm(q, qs)}, "
                    f"second half minus first half {pm(d, ds)} ({100 * d / q:+.1f} %)"
                    f"{'' if flat else ' (x)'}")
    total = on = 0
    for key, pts in model_groups(qmap):
        kept, left = usable(pts)
        runs = sum(p["runs"] for p in pts)
        reached = sum(p.get("runs_on_plateau", 0) for p in pts)
        total += len(pts)
        on += len(kept)
        left_out = ", ".join(f"{p['at']['layers']:g}" for p in left)
        rows.append(f"depth sweep, Q* = {key[0]:g}: {reached} of {runs} runs ended on their plateau; "
                    f"{len(kept)} of {len(pts)} points on it"
                    + (f", left out: L = {left_out}" if left else ""))
    rows.append(f"depth sweep: {on} of {total} points on their plateau and used for C3-C6")
    return ok, rows


def c2(paper):
    rows, ok = [], True
    for p in sorted(points(paper), key=lambda p: p["at"]["layers"]):
        e, es = metric(p, "charged_height_excess")
        r, rs = metric(p, "charge_height_corr")
        ok &= e > 3 * es and e > 0
        rows.append(f"L = {p['at']['layers']:.1f}, Q* = {p['at']['levitation_charge']:g}: the most "
                    f"charged tenth sits {pm(e, es)} d above the mean height; "
                    f"corr(z, |Q|) = {pm(r, rs, 2)}")
    return ok, rows


def peak_text(fit):
    top = max(fit["layers"])
    if not fit["peak"] or fit["peak"] > top:
        return f"none within L <= {top:g}"
    return f"{fit['peak']:.2f} ± {fit['peak_stderr']:.2g}"


def judged_at(qref, per_q):
    """The verdict at Q*_ref, and the rows, with the Q* at which the claim holds."""
    holds = [q for q, ok, _ in per_q if ok]
    ref = next((ok for q, ok, _ in per_q if q == qref), False)
    rows = [f"Q* = {q:g} ({'holds' if ok else 'fails'}): {text}" for q, ok, text in per_q]
    rows.append("holds at Q* = " + (", ".join(f"{q:g}" for q in holds) or "none")
                + f"; Q*_ref = {qref:g}")
    return (True if ref else ("partial" if holds else False)), rows


def c3_fields(qmap):
    """Per Q* of the paper's model: the points used, the peak of |Q| over L (with its parabola
    vertex when interior) and the Eq. 3 fits with eps free and held."""
    all_fits = fits(qmap)
    for key, pts in model_groups(qmap):
        kept, _ = usable(pts)
        pk = peak_of(kept, "mean_abs_charge")
        yield {"key": key, "pts": pts, "kept": kept, "peak": pk,
               "vertex": vertex(kept, pk["k"]) if pk["interior"] else None,
               "fit": find_fit(all_fits, key, "mean_abs_charge"),
               "fit7": find_fit(all_fits, key, "mean_abs_charge", fit_eps=False)}


def c3(qmap, qref):
    per_q = []
    peaks = []
    for f in c3_fields(qmap):
        key, kept, pk, fit, fit7 = f["key"], f["kept"], f["peak"], f["fit"], f["fit7"]
        text = (f"max |Q| = {pm(pk['mean'], pk['stderr'])} at L = {pk['layers']:g} "
                f"(|Q| at L = {kept[0]['at']['layers']:g}: {pm(*metric(kept[0], 'mean_abs_charge'))}, "
                f"at L = {kept[-1]['at']['layers']:g}: {pm(*metric(kept[-1], 'mean_abs_charge'))})")
        if pk["interior"]:
            peaks.append((key[0], pk["layers"], f["vertex"]))
            text += f"; interior peak, parabola vertex L = {f['vertex']:.1f}"
        else:
            text += "; no interior peak"
        if fit:
            text += (f"; Eq. 3 fit: ε = {pm(fit['eps']['value'], fit['eps']['stderr'])}, "
                     f"β = {pm(fit['beta']['value'], fit['beta']['stderr'])}, peak L = {peak_text(fit)}, "
                     f"χ²/dof = {fit['chi2_per_dof']:.3g}")
        if fit7:
            text += f"; ε = 0.7 held: χ²/dof = {fit7['chi2_per_dof']:.3g}, peak L = {peak_text(fit7)}"
        per_q.append((key[0], pk["interior"] and 6 <= pk["layers"] <= 12, text))
    ok, rows = judged_at(qref, per_q)
    if peaks:
        rows.append("interior peaks: " + "; ".join(f"Q* = {q:g} at L = {l:g} ({v:.1f})"
                                                  for q, l, v in peaks)
                    + f"; Q* range with a peak: {min(p[0] for p in peaks):g} to {max(p[0] for p in peaks):g}")
    return ok, rows


def c3_table(qmap):
    """One row per Q*: the peak of |Q| over L and the Eq. 3 fits, on the points used."""
    lines = ["| Q* | points used | max \\|Q\\| at L (vertex) | \\|Q\\| at the ends | interior peak "
             "| Eq. 3, ε free: ε, β, peak L, χ²/dof | ε = 0.7: χ²/dof |", "|" + "---|" * 7]
    for f in c3_fields(qmap):
        kept, pk, fit, fit7 = f["kept"], f["peak"], f["fit"], f["fit7"]
        where = f"{pk['layers']:g}" + (f" ({f['vertex']:.1f})" if pk["interior"] else "")
        ends = " / ".join(pm(*metric(p, "mean_abs_charge")) for p in (kept[0], kept[-1]))
        free = (f"{pm(fit['eps']['value'], fit['eps']['stderr'])}, "
                f"{pm(fit['beta']['value'], fit['beta']['stderr'])}, {peak_text(fit)}, "
                f"{fit['chi2_per_dof']:.3g}") if fit else "-"
        held = f"{fit7['chi2_per_dof']:.3g}" if fit7 else "-"
        lines.append(f"| {f['key'][0]:g} | {len(kept)} of {len(f['pts'])} | {pm(pk['mean'], pk['stderr'])} "
                     f"at {where} | {ends} | {'yes' if pk['interior'] else 'no'} | {free} | {held} |")
    return lines


def c4(qmap, qref):
    per_q = []
    for key, pts in model_groups(qmap):
        kept = [p for p in usable(pts)[0] if p["at"]["layers"] >= 3]
        tops = np.array([metric(p, "bed_top") for p in kept])
        text = "bed top (99 % of grains below) " + ", ".join(
            f"L={p['at']['layers']:g}: {t[0]:.1f}" for p, t in zip(kept, tops))
        per_q.append((key[0], bool(np.all(np.abs(tops[:, 0] - 13.5) < 2.0)), text))
    return judged_at(qref, per_q)


def c5(qmap, qref):
    per_q = []
    for key, pts in model_groups(qmap):
        ok, parts = True, []
        for p in usable(pts)[0]:
            f, fs = metric(p, "phi_max")
            deep = p["at"]["layers"] >= 11
            good = (RANDOM_LOOSE - 3 * fs <= f <= RANDOM_CLOSE + 3 * fs) if deep else f < 0.5
            ok &= good
            parts.append(f"L={p['at']['layers']:g}{'' if good else ' (x)'}: {pm(f, fs, 2)}")
        per_q.append((key[0], ok, "densest slice φ " + "; ".join(parts)))
    return judged_at(qref, per_q)


def c6(qmap, qref):
    per_q = []
    all_fits = fits(qmap)
    for key, pts in model_groups(qmap):
        kept = usable(pts)[0]
        lq = peak_of(kept, "mean_abs_charge")
        ll = peak_of(kept, "levitated")
        fit = find_fit(all_fits, key, "levitated", shift=3.0)
        shift = ll["layers"] - lq["layers"]
        ok = ll["interior"] and 1.5 <= shift <= 4.5 and fit is not None and fit["chi2_per_dof"] < 3
        text = (f"levitated max {pm(ll['mean'], ll['stderr'])} at L = {ll['layers']:g} "
                f"({'interior' if ll['interior'] else 'not interior'}); |Q| max at L = {lq['layers']:g}; "
                f"shift {shift:+g} layers")
        if fit:
            text += f"; Eq. 3 shifted by 3: χ²/dof = {fit['chi2_per_dof']:.3g}, peak L = {peak_text(fit)}"
        per_q.append((key[0], ok, text))
    return judged_at(qref, per_q)


def compare(sweep, label_of, reference_label, names):
    """z-scores of each variant against the reference at every L."""
    rows, failed = [], set()
    pts = points(sweep)
    for layers in sorted({p["at"]["layers"] for p in pts}):
        at_l = [p for p in pts if p["at"]["layers"] == layers]
        ref = next(p for p in at_l if label_of(p) == reference_label)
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
            rows.append(f"L={layers:g}, {label_of(p)} vs {reference_label}: " + "; ".join(parts))
    rows.append("disagreeing (> 5 % and > 3 sigma): " + (", ".join(sorted(failed)) or "none"))
    ok = True if not failed else (False if "mean_abs_charge" in failed else "partial")
    return ok, rows


def model_choices(qmap, wait, erase):
    """What the other readings of the model give, against the paper's, point by point."""
    rows = []
    ours = {(p["at"]["levitation_charge"], p["at"]["layers"]): p for p in points(qmap)
            if p["at"]["rule"] == "share" and p["at"].get("reentry", "immediate") == "immediate"}
    for label, sweep in (("wait", wait), ("erase", erase)):
        for key, pts in sorted(by_group(points(sweep)).items()):
            pk = peak_of(pts, "mean_abs_charge")
            parts = []
            for p in pts:
                mine = ours.get((key[0], p["at"]["layers"]))
                q = metric(p, "mean_abs_charge")
                text = f"L={p['at']['layers']:g}: |Q| {pm(*q)}"
                if mine:
                    text += f" (immediate, share: {pm(*metric(mine, 'mean_abs_charge'))})"
                if label == "wait":
                    text += f", {metric(p, 'effective_layers')[0]:.1f} layers in the box"
                parts.append(text)
            rows.append(f"{label}, Q* = {key[0]:g}: max |Q| at L = {pk['layers']:g} "
                        f"({'interior peak' if pk['interior'] else 'no interior peak'}); " + "; ".join(parts))
    return rows


def mechanism(qmap, qref):
    """A table of what sets |Q| at Q*_ref, depth by depth: charging (collisions), the sinks
    (removal, floor), the packing, and the grains still growing."""
    groups = dict(model_groups(qmap))
    key = next(k for k in groups if k[0] == qref)
    head = ("| L | mean \\|Q\\| | collisions / grain / t | removals / grain / t | floor hits / grain / t "
            "| densest φ | bed top (d) | growing |")
    lines = [head, "|" + "---|" * 8]
    for p in groups[key]:
        cells = [f"{p['at']['layers']:g}"]
        for name, digits in (("mean_abs_charge", 3), ("collision_rate", 3), ("removal_rate", 2),
                             ("floor_rate", 3), ("phi_max", 2), ("bed_top", 3), ("growing", 2)):
            m, s = metric(p, name)
            cells.append(f"{m:.{digits}g}" + (f" ± {s:.1g}" if name == "mean_abs_charge" else ""))
        lines.append("| " + " | ".join(cells) + " |")
    return lines


NAMES = [("mean_abs_charge", False), ("levitated", True), ("phi_max", False), ("bed_top", False)]


def verdict(ok):
    return {True: "reproduced", False: "not reproduced", "partial": "partly reproduced"}[ok]


def main():
    study, out = sys.argv[1], sys.argv[2]
    sub = lambda name: os.path.join(study, name)  # noqa: E731
    qref = reference(sub("qmap"))
    results = {
        "C1 steady plateau": c1(sub("long"), sub("qmap")),
        "C2 most charged near the top": c2(sub("paper")),
        "C3 mean |Q| peaks at intermediate L": c3(sub("qmap"), qref),
        "C4 bed extends to ~13-14 d for any L": c4(sub("qmap"), qref),
        "C5 solid bottom for L >= 11, fluid below": c5(sub("qmap"), qref),
        "C6 levitated count = Eq. 3 shifted by 3": c6(sub("qmap"), qref),
        "C7 8x8, 11x11, 13x13 agree": compare(sub("boxes"), lambda p: f"box {p['at']['box']:g}",
                                              "box 8", NAMES),
        "C8 walls and periodic agree": compare(sub("walls"), lambda p: p["at"]["sides"], "periodic",
                                               NAMES),
    }
    choices = model_choices(sub("qmap"), sub("wait"), sub("erase"))
    os.makedirs(out, exist_ok=True)
    lines = [f"Q*_ref = {qref:g}", "", "| claim | verdict |", "|---|---|"]
    lines += [f"| {name} | {verdict(ok)} |" for name, (ok, _) in results.items()]
    for name, (ok, rows) in results.items():
        lines += ["", f"### {name}: {verdict(ok)}", ""] + [f"- {r}" for r in rows]
    lines += ["", "### Other readings of the model", ""] + [f"- {r}" for r in choices]
    lines += ["", "### C3 by field", ""] + c3_table(sub("qmap"))
    lines += ["", f"### What sets |Q| at Q*_ref = {qref:g}", ""] + mechanism(sub("qmap"), qref)
    with open(os.path.join(out, "claims.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(out, "claims.json"), "w") as f:
        json.dump({"qstar_ref": qref,
                   "claims": {k: {"verdict": verdict(ok), "measurements": rows}
                              for k, (ok, rows) in results.items()},
                   "other_readings": choices}, f, indent=1)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
