#!/usr/bin/python3
"""Peers side by side: sdlc and two VTK pipelines on the same SDL files, each
as a child process timed like bench/workload_driver.cpp does (wall time on the
monotonic clock, CPU time = user + system from wait4, peak resident memory).

  VTK ruled  vtkRuledSurfaceFilter (point walk) between each pair of
             consecutive contours of one name: a band per pair, no caps, no
             branching (each name is one open tube).
  VTK voxel  vtkVoxelContoursToSurfaceFilter over every contour of every
             section: a signed distance volume (in-plane voxel = the median
             contour edge, one voxel per section) and marching cubes. Needs
             no correspondence.

Both read the SDL text in Python (numpy parses the numbers) and write a binary
PLY, as sdlc does; each child prints its phases (read, surface, write) on
standard error. IMOD and SlicerRT are not installable here (not in Debian),
so they are absent; no reimplementation of either is offered as a peer.

  /usr/bin/python3 bench/peers/peers.py --sdlc build/sdlc --driver build/bench/workload_driver \
      [--real DIR_OF_SDL] [--runs N] [--only NAME,...] [--pause S]

The system Python is the one with VTK (python3-vtk9).
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time

# ----------------------------------------------------------------- reading SDL

_HEADER = re.compile(rb"\{\s*(SECTION|CONTOUR)\s+([A-Za-z_][A-Za-z0-9_.:-]*)(?:\s+[0-9]+)?")
_ADJ = re.compile(rb"\{\s*ADJ(?:NEXT|PREV)(?:\s*\{[^{}]*\})+\s*\}")
_COMMENT = re.compile(rb"%[^\n]*")
_BRACES = bytes.maketrans(b"{}", b"  ")


def read_sdl(path):
    """Sections in file order, each a list of (name, points as an n x 3 array)."""
    import numpy as np
    text = open(path, "rb").read()
    text = _ADJ.sub(b" ", _COMMENT.sub(b" ", text))
    heads = list(_HEADER.finditer(text))
    sections = []
    for i, h in enumerate(heads):
        if h.group(1) == b"SECTION":
            sections.append([])
            continue
        end = heads[i + 1].start() if i + 1 < len(heads) else len(text)
        nums = np.array(text[h.end():end].translate(_BRACES).split(), dtype=float)
        sections[-1].append((h.group(2).decode(), nums.reshape(-1, 3)))
    return sections


# ----------------------------------------------------------------- the peers

def write_ply(poly, out):
    from vtkmodules.vtkIOPLY import vtkPLYWriter
    w = vtkPLYWriter()
    w.SetFileTypeToBinary()
    w.SetInputData(poly)
    w.SetFileName(out)
    w.Write()


def polydata(rings, closed_lines):
    """One vtkPolyData of the rings: closed polylines, or polygons."""
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    pts = np.ascontiguousarray(np.concatenate(rings))
    conn, offs, at = [], [0], 0
    for r in rings:
        ids = np.arange(at, at + len(r))
        if closed_lines:
            ids = np.append(ids, at)
        conn.append(ids)
        offs.append(offs[-1] + len(ids))
        at += len(r)
    cells = vtkCellArray()
    cells.SetData(numpy_to_vtkIdTypeArray(np.array(offs, dtype=np.int64), deep=True),
                  numpy_to_vtkIdTypeArray(np.concatenate(conn).astype(np.int64), deep=True))
    p = vtkPoints()
    p.SetData(numpy_to_vtk(pts, deep=True))
    poly = vtkPolyData()
    poly.SetPoints(p)
    if closed_lines:
        poly.SetLines(cells)
    else:
        poly.SetPolys(cells)
    return poly


def peer_ruled(sections):
    from vtkmodules.vtkFiltersCore import vtkAppendPolyData
    from vtkmodules.vtkFiltersModeling import vtkRuledSurfaceFilter
    chains = {}
    for s in sections:
        for name, pts in s:
            chains.setdefault(name, []).append(pts)
    append = vtkAppendPolyData()
    for rings in chains.values():
        if len(rings) < 2:
            continue
        f = vtkRuledSurfaceFilter()
        f.SetInputData(polydata(rings, True))
        f.SetRuledModeToPointWalk()
        f.CloseSurfaceOff()
        f.Update()
        append.AddInputData(f.GetOutput())
    append.Update()
    return append.GetOutput()


def peer_voxel(sections):
    import numpy as np
    from vtkmodules.vtkFiltersGeneral import vtkVoxelContoursToSurfaceFilter
    edges = np.concatenate([np.linalg.norm(np.diff(np.vstack([p, p[:1]]), axis=0), axis=1)
                            for s in sections for _, p in s])
    voxel = float(np.median(edges[edges > 0]))
    rings = []
    for k, s in enumerate(sections):  # sections in file order: one voxel each
        for _, p in s:
            q = p.copy()
            q[:, :2] /= voxel
            q[:, 2] = k
            rings.append(q)
    f = vtkVoxelContoursToSurfaceFilter()
    f.SetInputData(polydata(rings, False))
    f.SetMemoryLimitInBytes(256 * 1024 * 1024)
    f.Update()
    return f.GetOutput()


def run_peer(kind, src, out):
    t0 = time.monotonic()
    sections = read_sdl(src)
    t1 = time.monotonic()
    poly = peer_ruled(sections) if kind == "ruled" else peer_voxel(sections)
    t2 = time.monotonic()
    write_ply(poly, out)
    t3 = time.monotonic()
    print(f"{kind}: read {t1 - t0:.3f} s, surface {t2 - t1:.3f} s ({poly.GetNumberOfPolys()} triangles), "
          f"write {t3 - t2:.3f} s", file=sys.stderr)


# ----------------------------------------------------------------- timing

def timed(argv, err_path):
    """Wall s, CPU s (user + system), peak MB (10^6 bytes, as the inputs' sizes) and exit status of one child."""
    t0 = time.monotonic()
    with open(err_path, "wb") as err, open(os.devnull, "wb") as null:
        child = subprocess.Popen(argv, stdout=null, stderr=err)
        _, status, use = os.wait4(child.pid, 0)
        child.returncode = os.waitstatus_to_exitcode(status)
    wall = time.monotonic() - t0
    return wall, use.ru_utime + use.ru_stime, use.ru_maxrss * 1024 / 1e6, child.returncode  # ru_maxrss: KiB


def paused(seconds, run):
    if seconds > 0:
        time.sleep(seconds)
    return run()


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--peer":
        run_peer(sys.argv[2], sys.argv[3], sys.argv[4])
        return 0
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sdlc", default="build/sdlc")
    ap.add_argument("--driver", default="build/bench/workload_driver", help="writes the workloads (--write)")
    ap.add_argument("--real", help="a folder of SDL files (e.g. from sdlc import) to compare on as well")
    ap.add_argument("--runs", type=int, default=1, help="runs per tool and input; the median is shown")
    ap.add_argument("--only", help="comma-separated input names (tube, tree, bundle, or a real file's stem)")
    ap.add_argument("--pause", type=float, default=0,
                    help="seconds idle before each run: every tool meets memory the host has taken back, as a "
                         "lone run does (see bench/workload_driver.cpp)")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="sdlc_peers_")
    subprocess.run([a.driver, "--write", tmp], check=True, stdout=subprocess.DEVNULL)
    inputs = [(w, os.path.join(tmp, f"{w}_named.sdl"), os.path.join(tmp, f"{w}_anonymous.sdl"))
              for w in ("tube", "tree", "bundle")]
    if a.real:
        for f in sorted(os.listdir(a.real)):
            if f.endswith(".sdl"):
                inputs.append((f[:-4], os.path.join(a.real, f), None))
    if a.only:
        keep = set(a.only.split(","))
        inputs = [i for i in inputs if i[0] in keep]
    me = [sys.executable, os.path.abspath(__file__), "--peer"]
    out, err = os.path.join(tmp, "out.ply"), os.path.join(tmp, "err.txt")
    tools = [
        ("sdlc by name", lambda named, anon: [a.sdlc, named, "-o", out, "-Wno-isolated-contour"]),
        ("sdlc --infer=auto", lambda named, anon: anon and [a.sdlc, anon, "-o", out, "-Wno-isolated-contour",
                                                             "--infer=auto"]),
        ("VTK ruled", lambda named, anon: me + ["ruled", named, out]),
        ("VTK voxel", lambda named, anon: me + ["voxel", named, out]),
    ]
    idle = f", each after {a.pause:g} s idle" if a.pause > 0 else ""
    print(f"whole process, median of {a.runs}{idle}: wall s / CPU s / peak MB; load average {os.getloadavg()[0]:.1f}")
    print("| input | MB | " + " | ".join(t for t, _ in tools) + " |")
    print("|---|---|" + "---|" * len(tools))
    for name, named, anon in inputs:
        cells = []
        for tool, argv_of in tools:
            argv = argv_of(named, anon)
            if not argv:
                cells.append("-")
                continue
            got = sorted((paused(a.pause, lambda: timed(argv, err)) for _ in range(a.runs)), key=lambda r: r[0])
            wall, cpu, peak, status = got[len(got) // 2]
            note = open(err, encoding="utf-8", errors="replace").read().strip().splitlines()
            if status != 0:
                cells.append(f"failed ({status})")
                print(f"  {tool} on {name}: exit {status}: {note[-1] if note else ''}", file=sys.stderr)
            else:
                cells.append(f"{wall:.2f} / {cpu:.2f} / {peak:.0f}")
                if tool.startswith("VTK") and note:
                    print(f"  {tool} on {name}: {note[-1]}", file=sys.stderr)
        print(f"| {name} | {os.path.getsize(named) / 1e6:.1f} | " + " | ".join(cells) + " |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
