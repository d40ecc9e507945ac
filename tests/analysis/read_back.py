"""Reads a trajectory or snapshot with a reader that shares no code with grainstorm and compares
it with the reference the test wrote from Simulation::snapshot().

    read_back.py gsd|lammps|vtp|extxyz|paraview|paraview-gsd FILE REFERENCE.json

Exits 0 when every value matches (exactly, at the precision the format stores), else prints the
first difference and exits 1. gsd: gsd.hoomd (python3-gsd); lammps: the parser below, written from
the LAMMPS `dump custom` documentation; vtp: vtkXMLPolyDataReader (python3-vtk9); extxyz: ASE
(python3-ase); paraview: ParaView's own reader of the .vtp, under pvbatch; paraview-gsd: the GSD
trajectory through scripts/paraview/grainstorm_gsd_reader.py, under pvbatch, every time step.
"""
import json
import sys

import os

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def fail(message):
    print("MISMATCH:", message)
    sys.exit(1)


def same(name, got, want):
    got, want = np.asarray(got), np.asarray(want)
    if got.shape != want.shape:
        fail(f"{name}: shape {got.shape}, want {want.shape}")
    if not np.array_equal(got, want):
        k = np.argwhere(got != want)[0]
        fail(f"{name}{list(k)}: {got[tuple(k)]!r}, want {want[tuple(k)]!r}")


def charge(frame):
    return np.asarray(frame["top"]) + np.asarray(frame["bottom"])


def read_gsd(path, ref):
    import gsd.hoomd
    frames = gsd.hoomd.open(path, "rb")
    if len(frames) != len(ref["frames"]):
        fail(f"{len(frames)} frames, want {len(ref['frames'])}")
    half = np.asarray(ref["box"]) / 2
    for got, want in zip(frames, ref["frames"]):
        tag = f"step {want['step']}: "
        same(tag + "step", got.configuration.step, want["step"])
        same(tag + "box", got.configuration.box, np.float32(ref["box"] + [0, 0, 0]))
        same(tag + "N", got.particles.N, len(want["id"]))
        same(tag + "types", got.particles.types, ["G"])
        same(tag + "position", got.particles.position,
             np.float32(np.asarray(want["pos"]) - half))
        same(tag + "velocity", got.particles.velocity, np.float32(want["vel"]))
        same(tag + "diameter", got.particles.diameter, np.float32(want["diameter"]))
        same(tag + "charge", got.particles.charge, np.float32(charge(want)))
        same(tag + "time", got.log["time"], [want["time"]])
        same(tag + "id", got.log["particles/id"], want["id"])
        same(tag + "top", got.log["particles/top"], want["top"])
        same(tag + "bottom", got.log["particles/bottom"], want["bottom"])
        same(tag + "contacts", got.log["particles/contacts"], want["contacts"])
    return len(frames)


def parse_lammps_dump(path):
    """Frames of a LAMMPS text dump: {"ITEM name": lines} with the ATOMS table as columns."""
    frames, lines = [], open(path).read().split("\n")
    k = 0
    while k < len(lines) and lines[k]:
        frame = {}
        while k < len(lines) and lines[k].startswith("ITEM: "):
            item = lines[k][6:]
            k += 1
            if item.startswith("ATOMS"):
                columns = item.split()[1:]
                n = int(frame["NUMBER OF ATOMS"][0])
                rows = [lines[k + r].split() for r in range(n)]
                k += n
                frame["ATOMS"] = {c: [row[i] for row in rows] for i, c in enumerate(columns)}
                break
            body = []
            while k < len(lines) and lines[k] and not lines[k].startswith("ITEM: "):
                body.append(lines[k])
                k += 1
            frame[item] = body
        frames.append(frame)
    return frames


def read_lammps(path, ref):
    frames = parse_lammps_dump(path)
    if len(frames) != len(ref["frames"]):
        fail(f"{len(frames)} frames, want {len(ref['frames'])}")
    for got, want in zip(frames, ref["frames"]):
        tag = f"step {want['step']}: "
        same(tag + "TIMESTEP", int(got["TIMESTEP"][0]), want["step"])
        same(tag + "TIME", float(got["TIME"][0]), want["time"])
        bounds = [ln.split() for ln in got[next(k for k in got if k.startswith("BOX BOUNDS"))]]
        same(tag + "box", [[float(a), float(b)] for a, b in bounds],
             [[0.0, side] for side in ref["box"]])
        atoms = got["ATOMS"]
        same(tag + "id", [int(v) - 1 for v in atoms["id"]], want["id"])
        same(tag + "type", [int(v) for v in atoms["type"]], [1] * len(want["id"]))
        pos = np.asarray(want["pos"])
        vel = np.asarray(want["vel"])
        for axis, name in enumerate("xyz"):
            same(tag + name, [float(v) for v in atoms[name]], pos[:, axis])
            same(tag + "v" + name, [float(v) for v in atoms["v" + name]], vel[:, axis])
        same(tag + "diameter", [float(v) for v in atoms["diameter"]], want["diameter"])
        same(tag + "contacts", [int(v) for v in atoms["contacts"]], want["contacts"])
        same(tag + "q", [float(v) for v in atoms["q"]], charge(want))
        same(tag + "top", [float(v) for v in atoms["top"]], want["top"])
        same(tag + "bottom", [float(v) for v in atoms["bottom"]], want["bottom"])
    return len(frames)


def check_poly_data(data, want):
    from vtk.util.numpy_support import vtk_to_numpy
    points = data.GetPointData()
    names = sorted(points.GetArrayName(i) for i in range(points.GetNumberOfArrays()))
    same("arrays", names, sorted(["id", "diameter", "contacts", "velocity", "charge", "top",
                                  "bottom"]))
    same("points", vtk_to_numpy(data.GetPoints().GetData()), want["pos"])
    same("verts", data.GetNumberOfVerts(), len(want["id"]))
    for name, values in [("id", want["id"]), ("diameter", want["diameter"]),
                         ("contacts", want["contacts"]), ("velocity", want["vel"]),
                         ("charge", charge(want)), ("top", want["top"]),
                         ("bottom", want["bottom"])]:
        same(name, vtk_to_numpy(points.GetArray(name)), values)
    field = data.GetFieldData().GetArray("TimeValue")
    same("TimeValue", field.GetValue(0), want["time"])


def read_vtp(path, ref):
    import vtk
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    check_poly_data(reader.GetOutput(), ref["frames"][-1])
    return 1


def read_paraview(path, ref):
    from paraview import servermanager
    from paraview.simple import OpenDataFile
    reader = OpenDataFile(path)
    reader.UpdatePipeline()
    check_poly_data(servermanager.Fetch(reader), ref["frames"][-1])
    return 1


def python_plugins_on_python_311():
    """Debian 12's ParaView 5.11 loads Python plugins with inspect.getargspec, which Python 3.11
    removed: give it back, as scripts/paraview/grainstorm_gsd_reader.py's usage says."""
    import collections
    import inspect
    if not hasattr(inspect, "getargspec"):
        spec = collections.namedtuple("ArgSpec", "args varargs keywords defaults")
        inspect.getargspec = lambda f: spec(*inspect.getfullargspec(f)[:4])


def read_paraview_gsd(path, ref):
    python_plugins_on_python_311()
    from paraview.simple import LoadPlugin, OpenDataFile
    from vtk.util.numpy_support import vtk_to_numpy
    LoadPlugin(os.path.join(ROOT, "scripts/paraview/grainstorm_gsd_reader.py"), ns=globals())
    reader = OpenDataFile(path)
    times = list(reader.TimestepValues)
    same("time steps", times, [f["time"] for f in ref["frames"]])
    half = np.asarray(ref["box"]) / 2
    for t, want in zip(times, ref["frames"]):
        tag = f"step {want['step']}: "
        reader.UpdatePipeline(t)
        data = reader.GetClientSideObject().GetOutputDataObject(0)
        same(tag + "points", vtk_to_numpy(data.GetPoints().GetData()),
             np.float32(np.asarray(want["pos"]) - half).astype(np.float64) + half)
        same(tag + "verts", data.GetNumberOfVerts(), len(want["id"]))
        points = data.GetPointData()
        for name, values in [("id", want["id"]), ("contacts", want["contacts"]),
                             ("top", want["top"]), ("bottom", want["bottom"]),
                             ("diameter", np.float32(want["diameter"])),
                             ("velocity", np.float32(want["vel"])),
                             ("charge", np.float32(charge(want)))]:
            same(tag + name, vtk_to_numpy(points.GetArray(name)), values)
        same(tag + "step", data.GetFieldData().GetArray("step").GetValue(0), want["step"])
    return len(times)


def read_extxyz(path, ref):
    import ase.io
    atoms = ase.io.read(path, format="extxyz")
    want = ref["frames"][-1]
    same("symbols", sorted(set(atoms.get_chemical_symbols())), ["X"])
    same("positions", atoms.get_positions(), want["pos"])
    same("cell", atoms.cell.lengths(), ref["box"])
    same("pbc", list(atoms.pbc), [True, True, False])
    same("charges", atoms.get_initial_charges(), charge(want))
    for name, values in [("velo", want["vel"]), ("diameter", want["diameter"]),
                         ("radius", np.asarray(want["diameter"]) / 2), ("id", want["id"]),
                         ("contacts", want["contacts"]), ("top", want["top"]),
                         ("bottom", want["bottom"])]:
        same(name, atoms.arrays[name], values)
    same("Time", atoms.info["Time"], want["time"])
    return 1


def main():
    mode, path, reference = sys.argv[1:4]
    ref = json.load(open(reference))
    readers = {"gsd": read_gsd, "lammps": read_lammps, "vtp": read_vtp,
               "paraview": read_paraview, "paraview-gsd": read_paraview_gsd,
               "extxyz": read_extxyz}
    print(f"{mode}: {readers[mode](path, ref)} frame(s) equal to the snapshots")


if __name__ == "__main__":
    main()
