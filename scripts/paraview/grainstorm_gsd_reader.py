"""A ParaView reader of grainstorm's GSD trajectories (output.trajectory with "format": "gsd").

ParaView 5.11 has no reader of GSD files; this plugin is one. In the GUI: Tools > Manage Plugins >
Load New, pick this file, then open the .gsd. In pvpython or pvbatch:

    from paraview.simple import LoadPlugin, OpenDataFile
    LoadPlugin("scripts/paraview/grainstorm_gsd_reader.py", ns=globals())
    reader = OpenDataFile("out/trajectory.gsd")

Debian 12's ParaView 5.11 loads no Python plugin at all under Python 3.11 (its loader calls
inspect.getargspec, which 3.11 removed); run this first, in the script or the GUI's Python Shell:

    import collections, inspect
    spec = collections.namedtuple("ArgSpec", "args varargs keywords defaults")
    inspect.getargspec = lambda f: spec(*inspect.getfullargspec(f)[:4])

Each frame is a vtkPolyData with a vertex per grain, at the frame's simulated time (the
animation's time steps): points in the run's own coordinates (HOOMD's centring undone), point
data id, diameter, contacts, velocity and, with charging, charge, top and bottom; field data
TimeValue and step. It reads with gsd.hoomd (Debian python3-gsd), which ParaView's Python imports.
"""
import numpy as np
from paraview.util.vtkAlgorithm import VTKPythonAlgorithmBase, smdomain, smhint, smproperty, smproxy
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util.numpy_support import numpy_to_vtkIdTypeArray
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as Pipeline


@smproxy.reader(name="GrainstormGsdReader", label="grainstorm GSD trajectory",
                extensions="gsd", file_description="grainstorm GSD trajectory")
class GrainstormGsdReader(VTKPythonAlgorithmBase):
    def __init__(self):
        VTKPythonAlgorithmBase.__init__(self, nInputPorts=0, nOutputPorts=1,
                                        outputType="vtkPolyData")
        self._path = None
        self._times = None

    @smproperty.stringvector(name="FileName")
    @smdomain.filelist()
    @smhint.filechooser(extensions="gsd", file_description="grainstorm GSD trajectory")
    def SetFileName(self, path):
        if path != self._path:
            self._path, self._times = path, None
            self.Modified()

    def _trajectory(self):
        import gsd.hoomd
        return gsd.hoomd.open(self._path, "rb")

    def _time_values(self):
        if self._times is None:
            self._times = np.array([frame.log["time"][0] for frame in self._trajectory()])
        return self._times

    @smproperty.doublevector(name="TimestepValues", information_only="1",
                             si_class="vtkSITimeStepsProperty")
    def GetTimestepValues(self):
        return self._time_values().tolist()

    def RequestInformation(self, request, in_info, out_info):
        info = out_info.GetInformationObject(0)
        times = self._time_values()
        info.Remove(Pipeline.TIME_STEPS())
        info.Remove(Pipeline.TIME_RANGE())
        for t in times:
            info.Append(Pipeline.TIME_STEPS(), t)
        info.Append(Pipeline.TIME_RANGE(), times[0])
        info.Append(Pipeline.TIME_RANGE(), times[-1])
        return 1

    def RequestData(self, request, in_info, out_info):
        info = out_info.GetInformationObject(0)
        times = self._time_values()
        wanted = info.Get(Pipeline.UPDATE_TIME_STEP()) if info.Has(Pipeline.UPDATE_TIME_STEP()) \
            else times[0]
        k = int(np.argmin(np.abs(times - wanted)))
        frame = self._trajectory()[k]
        n = int(frame.particles.N)
        half = np.asarray(frame.configuration.box[:3], dtype=np.float64) / 2
        output = dsa.WrapDataObject(vtkPolyData.GetData(out_info))
        output.Points = frame.particles.position.astype(np.float64) + half
        verts = vtkCellArray()
        verts.SetData(numpy_to_vtkIdTypeArray(np.arange(n + 1, dtype=np.int64), deep=True),
                      numpy_to_vtkIdTypeArray(np.arange(n, dtype=np.int64), deep=True))
        output.VTKObject.SetVerts(verts)
        arrays = {"id": frame.log["particles/id"], "diameter": frame.particles.diameter,
                  "contacts": frame.log["particles/contacts"],
                  "velocity": frame.particles.velocity}
        if "particles/top" in frame.log:
            arrays.update(charge=frame.particles.charge, top=frame.log["particles/top"],
                          bottom=frame.log["particles/bottom"])
        for name, values in arrays.items():
            output.PointData.append(np.ascontiguousarray(values), name)
        output.FieldData.append(np.array([times[k]]), "TimeValue")
        output.FieldData.append(np.array([int(frame.configuration.step)]), "step")
        return 1
