#!/usr/bin/env python3
"""VTK reads sdlc's STL and VTP as it reads its PLY.

    vtk_read.py SDLC EXAMPLES_DIR

compiles every example (but mistakes.sdl) to PLY, binary and ASCII STL and
VTP, reads each with VTK's own readers and requires the same number of
points and triangles and the same volume (vtkMassProperties); the VTP must
carry the `tube` cell data and the `tube_names` field data. Exits 77 (ctest:
skipped) when VTK is not installed (Debian: python3-vtk9, which lives in
Debian's /usr/bin/python3).
"""
import os
import pathlib
import subprocess
import sys
import tempfile

try:
    import vtk
except ImportError:
    debian = "/usr/bin/python3"
    if os.path.realpath(sys.executable) != os.path.realpath(debian) and os.path.exists(debian) \
            and not os.environ.get("SDLC_VTK_REEXEC"):
        os.environ["SDLC_VTK_REEXEC"] = "1"
        os.execv(debian, [debian] + sys.argv)
    print("skipped: VTK is not installed (apt-get install python3-vtk9)")
    sys.exit(77)


def read(path):
    ext = path.suffix
    reader = {".ply": vtk.vtkPLYReader, ".stl": vtk.vtkSTLReader, ".vtp": vtk.vtkXMLPolyDataReader}[ext]()
    reader.SetFileName(str(path))
    reader.Update()
    return reader.GetOutput()


def volume(poly):
    mass = vtk.vtkMassProperties()
    mass.SetInputData(poly)
    mass.Update()
    return mass.GetVolume()


def main():
    sdlc, examples = sys.argv[1], pathlib.Path(sys.argv[2])
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        for ex in sorted(examples.glob("*.sdl")):
            if ex.name == "mistakes.sdl":
                continue
            outs = {}
            for name, extra in (("m.ply", []), ("m.stl", []), ("a.stl", ["--stl-encoding=ascii"]), ("m.vtp", [])):
                out = pathlib.Path(tmp) / name
                subprocess.run([sdlc, str(ex), "-o", str(out)] + extra, check=True)
                outs[name] = read(out)
            ply = outs["m.ply"]
            want = (ply.GetNumberOfPoints(), ply.GetNumberOfCells(), volume(ply))
            for name, poly in outs.items():
                got = (poly.GetNumberOfPoints(), poly.GetNumberOfCells(), volume(poly))
                ok = got[:2] == want[:2] and abs(got[2] - want[2]) <= 1e-6 * abs(want[2])
                if name == "m.vtp":
                    tube = poly.GetCellData().GetArray("tube")
                    names = poly.GetFieldData().GetAbstractArray("tube_names")
                    ok = ok and tube is not None and tube.GetNumberOfTuples() == want[1] and names is not None
                print("%s %s: points %d, triangles %d, volume %.6g %s"
                      % (ex.name, name, got[0], got[1], got[2], "ok" if ok else "DIFFERS from the PLY"))
                failures += not ok
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
