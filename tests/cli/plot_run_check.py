#!/usr/bin/env python3
"""CTest cli.plot_run: scripts/plot_run.py on real `grainstorm run --out` directories.

usage: plot_run_check.py GRAINSTORM PLOT_RUN_PY

Runs a tiny charged scene (30 grains: gravity, vibrating floor, field, charging; 2000 steps, a
frame every 200) and the same scene without field and charging, plots both, reads the PNGs back with
matplotlib.image and checks their pixel size; then checks that a directory without frames.jsonl
gives exit status 1 and an `error: ...frames.jsonl...` line, not a traceback. Exits 77 (skipped)
when this python has no matplotlib.
"""
import json
import os
import subprocess
import sys
import tempfile

SKIP = 77
SIZE = (440, 1300)  # rows, columns: plot_run.py's 13 x 4.4 in at 100 dpi


def scene(charging):
    effects = {"gravity": {"g": 1}, "vibrating_floor": {"amplitude": 0.5, "frequency": 0.859}}
    if charging:  # the field needs charging
        effects["field"] = {"levitation_charge": 20}
        effects["charging"] = {"rule": "share"}
    return {"version": 1, "name": "plot-run-check" + ("" if charging else "-uncharged"),
            "seed": 3, "box": {"x": 4, "y": 4, "sides": "periodic"},
            "grains": {"count": 30, "polydispersity": 0.1},
            "effects": effects,
            "run": {"steps": 2000, "warmup_steps": 600}, "output": {"every": 200}}


def run(cmd, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                          timeout=120, **kw)


def fail(message, proc=None):
    print("FAIL:", message, file=sys.stderr)
    if proc is not None:
        print("stdout:", proc.stdout, "\nstderr:", proc.stderr, file=sys.stderr)
    sys.exit(1)


def check_png(path, image):
    if not os.path.isfile(path):
        fail(f"{path} was not written")
    shape = image.imread(path).shape
    if shape[:2] != SIZE:
        fail(f"{path}: {shape[1]} x {shape[0]} pixels, expected {SIZE[1]} x {SIZE[0]}")


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    grainstorm, script = argv[1], argv[2]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.image as image
    except ImportError:
        print("matplotlib missing: skipped")
        return SKIP

    with tempfile.TemporaryDirectory(prefix="plot_run_check.") as tmp:
        for charging in (True, False):
            name = "charged" if charging else "uncharged"
            scene_path = os.path.join(tmp, f"{name}.json")
            with open(scene_path, "w") as f:
                json.dump(scene(charging), f)
            run_dir = os.path.join(tmp, name)
            proc = run([grainstorm, "run", scene_path, "--out", run_dir])
            if proc.returncode != 0:
                fail(f"grainstorm run {name}: exit status {proc.returncode}", proc)
            with open(os.path.join(run_dir, "frames.jsonl")) as f:
                frames = [json.loads(line) for line in f if line.strip()]
            if len(frames) != 10 or ("charge" in frames[0]) != charging:
                fail(f"{name}: {len(frames)} frames, charge {'charge' in frames[0]}")

            # the default output, RUN_DIR/run.png
            proc = run([sys.executable, script, run_dir])
            if proc.returncode != 0:
                fail(f"plot_run.py {name}: exit status {proc.returncode}", proc)
            check_png(os.path.join(run_dir, "run.png"), image)
            # an explicit OUT.png
            out = os.path.join(tmp, f"{name}-out.png")
            proc = run([sys.executable, script, run_dir, out])
            if proc.returncode != 0:
                fail(f"plot_run.py {name} OUT.png: exit status {proc.returncode}", proc)
            check_png(out, image)

        # a directory that is not a run: status 1, one clear error line
        empty = os.path.join(tmp, "empty")
        os.mkdir(empty)
        proc = run([sys.executable, script, empty])
        if proc.returncode != 1:
            fail(f"plot_run.py on a directory without frames.jsonl: exit status {proc.returncode}",
                 proc)
        if not proc.stderr.startswith("error: ") or "frames.jsonl" not in proc.stderr \
                or "Traceback" in proc.stderr:
            fail("plot_run.py on a directory without frames.jsonl: unclear message", proc)
        if os.path.exists(os.path.join(empty, "run.png")):
            fail("plot_run.py wrote a PNG for a directory without frames")
    print("plot_run.py: charged and uncharged runs plotted at "
          f"{SIZE[1]} x {SIZE[0]} pixels; missing frames.jsonl rejected")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
