#!/usr/bin/env python3
"""Table and plot of `grainstorm accuracy --json` studies (scripts/accuracy_study.sh).

Usage: accuracy_plot.py STUDY.json [STUDY.json ...] --table TABLE.md --plot PLOT.png
The table has one block per study: cost (dt, steps, wall time per run, particle-steps/s) and, per
observable, the relative error against the finest setting of its ladder with its noise (standard
error across seeds); significant biases (beyond 2 noise) in bold. The plot shows |relative error|
against wall time per run on log axes, one panel per observable and a line per ladder: filled
markers are significant, hollow ones are within the noise; bars are the noise (a bar that reaches
zero runs off the bottom of the panel) and errors below 1e-5 % (rounding) sit on the panel's floor.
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


FLOOR = 1e-5  # % : smaller |relative errors| (rounding-level) are drawn on the floor of the panel


def plain(value, _pos=None):
    """A tick label without exponents: 0.001, 0.5, 3, 20, 1e+04 only where it must."""
    return f"{value:g}"


def plot(studies, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    fig = plt.figure(figsize=(13, 8.5), constrained_layout=True)
    grid = fig.add_gridspec(3, 3, height_ratios=[1, 1, 0.13])
    axes = [fig.add_subplot(grid[r, c]) for r in range(2) for c in range(3)]
    styles = {"steps_per_contact": ("o", "n_c"), "stiffness": ("s", "K1")}
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:red"]
    walls = [s["wall_seconds"] for study in studies for s in study["settings"]]
    xticks = [t for t in (1, 1.5, 2, 3, 5, 7, 10, 15, 20, 30, 50, 70, 100, 150, 200, 300, 500)
              if min(walls) / 1.3 <= t <= max(walls) * 1.3]
    for ax, name in zip(axes, OBSERVABLES):
        low, high, floored = math.inf, 0.0, False
        for color, study in zip(colors, studies):
            for ladder, (marker, _) in styles.items():
                rows = sorted((s for s in study["settings"] if s["ladder"] == ladder),
                              key=lambda s: s["wall_seconds"])
                xs, ys = [], []
                for s in rows:
                    o = s["observables"][name]
                    if o["relative_error"] is None or o["relative_error"] == 0:
                        continue  # the reference setting of the ladder
                    y = 100 * abs(o["relative_error"])
                    err = 100 * (o["relative_noise"] or 0)
                    if y < FLOOR:
                        y, floored = FLOOR, True
                    else:
                        low = min(low, y)
                    high = max(high, y + err)
                    # a log axis cannot show a bar below zero: a bar reaching zero runs off the
                    # bottom of the panel
                    below = err if err < y else y - FLOOR / 10
                    ax.errorbar(s["wall_seconds"], y, yerr=[[below], [err]], marker=marker,
                                ms=6, mew=1.4, color=color, ecolor=color, elinewidth=1,
                                capsize=3, capthick=1, alpha=0.9, ls="none", zorder=3,
                                mfc=color if o["significant"] else "white")
                    label = s["steps_per_contact"] if ladder == "steps_per_contact" else s["stiffness"]
                    if y > FLOOR:  # the floor's labels would pile up
                            ax.annotate(f"{label:g}", (s["wall_seconds"], y), fontsize=6.5,
                                    color=color, xytext=(4, 3), textcoords="offset points",
                                    zorder=4)
                    xs.append(s["wall_seconds"])
                    ys.append(y)
                ax.plot(xs, ys, color=color, lw=0.8, alpha=0.35, zorder=2)
        ax.set_xscale("log")
        ax.set_yscale("log")
        bottom = FLOOR / 2.5 if floored else max(FLOOR, low / 3)
        top = max(high * 2, bottom * 100)
        ax.set_ylim(bottom, top)
        ax.set_xlim(min(walls) / 1.15, max(walls) * 1.15)
        ax.xaxis.set_major_locator(matplotlib.ticker.FixedLocator(xticks))
        ax.xaxis.set_major_formatter(FuncFormatter(plain))
        ax.xaxis.set_minor_formatter(NullFormatter())
        # fewer than 2.5 decades: label 1, 2, 5 of each decade, else the decades alone
        subs = (1.0, 2.0, 5.0) if math.log10(top / bottom) < 2.5 else (1.0,)
        ax.yaxis.set_major_locator(LogLocator(base=10, subs=subs, numticks=8))
        ax.yaxis.set_major_formatter(FuncFormatter(plain))
        ax.yaxis.set_minor_formatter(NullFormatter())
        if floored:
            ax.axhline(FLOOR, color="0.5", lw=0.8, ls=":", zorder=1)
            ax.text(0.99, 0.98, f"dotted floor: |error| < {FLOOR:g} % (rounding)",
                    transform=ax.transAxes, ha="right", va="top", fontsize=7, color="0.35")
        ax.set_title(name)
        ax.set_xlabel("wall seconds per run")
        ax.set_ylabel("|relative error| (%)")
        ax.grid(True, which="major", alpha=0.35)
        ax.grid(True, which="minor", alpha=0.12)
    handles = []
    for color, study in zip(colors, studies):
        for ladder, (marker, symbol) in styles.items():
            handles.append(plt.Line2D([], [], color=color, marker=marker, ls="-", lw=0.8,
                                      label=f"{study['scene']}: {ladder} ladder (labels: {symbol})"))
    handles.append(plt.Line2D([], [], color="0.3", marker="o", ls="none", label="significant (> 2 noise)"))
    handles.append(plt.Line2D([], [], color="0.3", marker="o", mfc="white", mew=1.4, ls="none",
                              label="within the noise"))
    legend_ax = fig.add_subplot(grid[2, :])
    legend_ax.axis("off")
    legend_ax.legend(handles=handles, loc="center", ncol=3, fontsize=8.5, frameon=False)
    fig.suptitle("|relative error| against the finest setting of each ladder vs wall time per run "
                 "(bars: noise, one standard error of the difference)")
    fig.savefig(path, dpi=110)
    plt.close(fig)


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
