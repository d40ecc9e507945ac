#!/usr/bin/env python3
"""Table and plot of `grainstorm accuracy --json` studies (scripts/accuracy_study.sh).

Usage: accuracy_plot.py STUDY.json [STUDY.json ...] --table TABLE.md --plot PLOT.png
The table has one block per study: cost (dt, steps, wall time per run, particle-steps/s) and, per
observable, the relative error against the finest setting of its ladder with its noise (standard
error across seeds); significant biases (beyond 2 noise) in bold. The plot shows |relative error|
against wall time per run, one panel per observable: filled markers are significant, hollow ones
are within the noise.
"""
import argparse
import json
import math

OBSERVABLES = ["restitution", "max_overlap", "mean_abs_charge", "levitated", "bottom_phi",
               "collision_rate"]


def cell(o):
    rel, noise = o["relative_error"], o["relative_noise"]
    if rel is None:
        return "-"
    text = f"{100 * rel:+.2f} ± {100 * noise:.2f}" if noise else f"{100 * rel:+.2f}"
    return f"**{text}**" if o["significant"] else text


def table(studies):
    lines = []
    for study in studies:
        lines.append(f"### {study['scene']} ({study['grains']} grains, {study['seeds']} seeds)\n")
        lines.append("| ladder | n_c | K1 | dt | steps | wall s/run | cpu s/run | particle-steps/s | "
                     + " | ".join(f"{o} %" for o in OBSERVABLES) + " |")
        lines.append("|" + "---|" * (8 + len(OBSERVABLES)))
        for s in study["settings"]:
            obs = s["observables"]
            lines.append(
                f"| {s['ladder']} | {s['steps_per_contact']:g} | {s['stiffness']:g} | "
                f"{s['dt']:.3g} | {s['steps']} | {s['wall_seconds']:.2f} | "
                f"{s.get('cpu_seconds', float('nan')):.2f} | "
                f"{s['particle_steps_per_second']:.3g} | "
                + " | ".join(cell(obs[o]) for o in OBSERVABLES) + " |")
            for f in s["failures"]:
                lines.append(f"\nfailed run: {f}\n")
        lines.append("")
    return "\n".join(lines)


def plot(studies, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(13, 7.5))
    styles = {"steps_per_contact": "o", "stiffness": "s"}
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:red"]
    for ax, name in zip(axes.flat, OBSERVABLES):
        for color, study in zip(colors, studies):
            for ladder, marker in styles.items():
                rows = [s for s in study["settings"] if s["ladder"] == ladder]
                for s in rows:
                    o = s["observables"][name]
                    if o["relative_error"] is None or o["relative_error"] == 0:
                        continue
                    y = 100 * abs(o["relative_error"])
                    err = 100 * (o["relative_noise"] or 0)
                    # a log axis cannot show a bar below zero: clip it just above
                    ax.errorbar(s["wall_seconds"], y, yerr=[[min(err, 0.9 * y)], [err]],
                                marker=marker, color=color, capsize=2,
                                mfc=color if o["significant"] else "none", ls="none")
                    label = s["steps_per_contact"] if ladder == "steps_per_contact" else s["stiffness"]
                    ax.annotate(f"{label:g}", (s["wall_seconds"], y), fontsize=6,
                                xytext=(3, 3), textcoords="offset points", color=color)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(name)
        ax.set_xlabel("wall seconds per run")
        ax.set_ylabel("|relative error| %")
        ax.grid(True, which="both", alpha=0.3)
    handles = []
    for color, study in zip(colors, studies):
        for ladder, marker in styles.items():
            handles.append(plt.Line2D([], [], color=color, marker=marker, ls="none",
                                      label=f"{study['scene']}: {ladder} ladder"))
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=8)
    fig.suptitle("Error against the finest setting vs cost (filled: significant, hollow: within "
                 "noise; labels: n_c or K1)")
    fig.tight_layout(rect=(0, 0.05, 1, 0.96))
    fig.savefig(path, dpi=110)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("studies", nargs="+")
    parser.add_argument("--table", required=True)
    parser.add_argument("--plot", required=True)
    args = parser.parse_args()
    studies = [json.load(open(p)) for p in args.studies]
    with open(args.table, "w") as out:
        out.write(table(studies))
    plot(studies, args.plot)


if __name__ == "__main__":
    main()
