#!/usr/bin/env python3
"""Plots one run of `grainstorm run SCENE.json --out RUN_DIR`.

usage: plot_run.py RUN_DIR [OUT.png]          (OUT.png defaults to RUN_DIR/run.png)

Reads RUN_DIR/frames.jsonl (one frame per line), RUN_DIR/summary.json and RUN_DIR/scene.json
(either may be missing, as after an interrupted run) and draws three panels:

  1. mean |Q| per grain against time (`charge.mean_abs`); with no `charging` effect the panel
     says so instead,
  2. the levitated count against time (`levitated`: grains in `output.levitation_window`),
  3. the solids-fraction profile phi(z) (`profile.phi`, slices of `output.profile_slice` from
     z = 0 up to `output.profile_height`), z upwards: the mean over the frames after the
     summary's `measured_from` (the warm-up), or the last frame when there is no summary or no
     frame after it.

Panels 1 and 2 mark the end of the warm-up and, with a summary, its run average +- standard error.
The figure is 1300 x 440 pixels. Needs numpy and matplotlib only (Debian: /usr/bin/python3 with
python3-matplotlib). Exits with status 1 and `error: ...` on stderr when RUN_DIR holds no frames.
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "plots"))
from common import plt  # noqa: E402  (the figures' Agg backend)

import numpy as np  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

FIGSIZE = (13.0, 4.4)  # inches
DPI = 100  # 1300 x 440 pixels
DEFAULT_OUTPUT = {"levitation_window": [15.0, 21.0], "profile_slice": 1.0, "profile_height": 30.0}


class RunError(Exception):
    pass


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except FileNotFoundError:
        return None
    except (OSError, ValueError) as e:
        raise RunError(f"{path}: {e}") from None


def read_frames(run_dir):
    path = os.path.join(run_dir, "frames.jsonl")
    if not os.path.isdir(run_dir):
        raise RunError(f"{run_dir}: not a directory")
    if not os.path.isfile(path):
        raise RunError(f"{path}: no such file (RUN_DIR must be the --out directory of "
                       "`grainstorm run`)")
    frames = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            if not line.strip():
                continue
            try:
                frames.append(json.loads(line))
            except ValueError as e:
                raise RunError(f"{path}:{number}: not a JSON frame: {e}") from None
    if not frames:
        raise RunError(f"{path}: no frames")
    return frames


def profile_edges(output, slices):
    """Slice boundaries from z = 0; the last slice ends at profile_height."""
    width, height = output["profile_slice"], output["profile_height"]
    return np.minimum(np.arange(slices + 1) * width, height)


def mark_warmup(ax, t_from, t_end, average):
    """The end of the warm-up, and the run average +- standard error over the measured frames."""
    if t_from is not None:
        ax.axvline(t_from, color="0.5", ls=":", lw=1)
        ax.text(t_from, 0.5, "warm-up ends ", transform=ax.get_xaxis_transform(), fontsize=8,
                color="0.35", ha="right", va="center", rotation=90)
    if average and average.get("samples"):
        m, s = average["mean"], average["stderr"]
        span = [t_from or 0.0, t_end]
        ax.fill_between(span, m - s, m + s, color="tab:red", alpha=0.15, lw=0)
        ax.plot(span, [m, m], color="tab:red", lw=1.2,
                label=f"run average after warm-up: {m:.4g} ± {s:.2g}")
        ax.legend(loc="best", fontsize=8)


def plot(run_dir, out):
    frames = read_frames(run_dir)
    summary = read_json(os.path.join(run_dir, "summary.json"))
    scene = (summary or {}).get("scene") or read_json(os.path.join(run_dir, "scene.json")) or {}
    output = {**DEFAULT_OUTPUT, **scene.get("output", {})}
    averages = (summary or {}).get("averages", {})
    steps = np.array([f["step"] for f in frames])
    time = np.array([f["time"] for f in frames])

    # the frames the summary averages over: after measured_from; the time at which they start
    measured_from = (summary or {}).get("measured_from")
    measured = [f for f in frames if measured_from is not None and f["step"] > measured_from]
    t_from = None
    if measured_from is not None and measured_from > 0 and steps[-1] > 0:
        t_from = measured_from * time[-1] / steps[-1]  # fixed dt: time is proportional to step

    fig, (ax_q, ax_lev, ax_phi) = plt.subplots(
        1, 3, figsize=FIGSIZE, dpi=DPI, constrained_layout=True,
        gridspec_kw={"width_ratios": [1.25, 1.25, 0.8]})
    name = scene.get("name", os.path.basename(os.path.normpath(run_dir)))
    grains = frames[-1].get("grains")
    status = " (interrupted)" if (summary or {}).get("stopped") else ""
    if summary is None:
        status = " (no summary.json: unfinished run)"
    fig.suptitle(f"{name}: {grains} grains, {steps[-1]} steps, t = {time[-1]:.4g}{status}")

    if all("charge" in f for f in frames):
        ax_q.plot(time, [f["charge"]["mean_abs"] for f in frames], "o-", ms=3, lw=1)
        mark_warmup(ax_q, t_from, time[-1], averages.get("mean_abs_charge"))
        ax_q.set_ylabel("mean |Q| per grain (q0)")
        ax_q.set_ylim(bottom=0)
    else:
        ax_q.text(0.5, 0.5, "no charging in this scene:\nno charge is tracked", ha="center",
                  va="center", transform=ax_q.transAxes, color="0.35")
        ax_q.set_xticks([])
        ax_q.set_yticks([])
    ax_q.set_title("mean |Q| per grain")
    if ax_q.get_xticks().size:
        ax_q.set_xlabel("time (sqrt(d/g))")

    lo, hi = output["levitation_window"]
    ax_lev.plot(time, [f["levitated"] for f in frames], "o-", ms=3, lw=1, color="tab:green")
    mark_warmup(ax_lev, t_from, time[-1], averages.get("levitated"))
    ax_lev.set_title(f"levitated grains ({lo:g} <= z < {hi:g} d)")
    ax_lev.set_xlabel("time (sqrt(d/g))")
    ax_lev.set_ylabel("grains in the levitation window")
    ax_lev.set_ylim(bottom=0)
    ax_lev.yaxis.set_major_locator(MaxNLocator(integer=True))
    for ax in (ax_q, ax_lev):
        ax.grid(True, alpha=0.3)

    if measured:
        phi = np.mean([f["profile"]["phi"] for f in measured], axis=0)
        what = (f"mean of {len(measured)} frames after step {measured_from}"
                if len(measured) > 1 else f"the frame after step {measured_from}")
    else:
        phi = np.asarray(frames[-1]["profile"]["phi"], dtype=float)
        what = f"last frame (step {steps[-1]})"
    edges = profile_edges(output, len(phi))
    ax_phi.stairs(phi, edges, orientation="horizontal", fill=True, alpha=0.3, color="tab:blue")
    ax_phi.stairs(phi, edges, orientation="horizontal", color="tab:blue", lw=1.2)
    ax_phi.axhspan(lo, hi, color="tab:green", alpha=0.08, lw=0)
    ax_phi.text(0.97, (lo + hi) / 2, "levitation\nwindow", transform=ax_phi.get_yaxis_transform(),
                ha="right", va="center", fontsize=8, color="tab:green")
    ax_phi.set_ylim(0, edges[-1])
    ax_phi.set_xlim(0, max(0.7, 1.1 * float(np.max(phi)) if len(phi) else 0.7))
    ax_phi.set_title("solids fraction")
    ax_phi.set_xlabel(f"phi ({what})", fontsize=9)
    ax_phi.set_ylabel("z (d)")
    ax_phi.grid(True, alpha=0.3)

    fig.savefig(out, dpi=DPI)
    plt.close(fig)
    return out


def main(argv):
    if len(argv) not in (2, 3) or argv[1] in ("-h", "--help"):
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    run_dir = argv[1]
    out = argv[2] if len(argv) == 3 else os.path.join(run_dir, "run.png")
    try:
        print("wrote", plot(run_dir, out))
    except RunError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
