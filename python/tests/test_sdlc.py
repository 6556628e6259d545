"""The Python module: NumPy in, NumPy out, the command line's bytes, and
diagnostics as a structured exception. Run by `make check` (ctest `python`)
with PYTHONPATH=build/python and SDLC_BIN the command line under test."""

import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import sdlc

SDLC = os.environ.get("SDLC_BIN", "build/sdlc")
SOURCE = os.environ.get("SDLC_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SHARED = os.environ.get("SDLC_SHARED_DIR", os.path.join(SOURCE, "..", "shared"))


def square(side, z, x0=0.0):
    return np.array([[x0, 0, z], [x0 + side, 0, z], [x0 + side, side, z], [x0, side, z]], dtype=float)


def frustum(a, b, h):
    return h / 3 * (a * a + a * b + b * b)


def run_cli(*args):
    return subprocess.run([SDLC, *args], capture_output=True, text=True)


def test_compile_arrays_returns_numpy_mesh_and_report():
    mesh = sdlc.compile([[square(2, 0)], [square(3, 1)], [square(4, 2)]])
    assert mesh.vertices.dtype == np.float64 and mesh.vertices.shape == (12, 3)
    assert mesh.triangles.shape == (20, 3) and np.issubdtype(mesh.triangles.dtype, np.integer)
    assert mesh.triangles.min() == 0 and mesh.triangles.max() == 11
    r = mesh.report
    assert r["ok"] and r["genus"] == 0 and r["components"] == 1
    assert r["volume"] == pytest.approx(frustum(2, 3, 1) + frustum(3, 4, 1))
    assert r["area"] > 0
    assert [t["name"] for t in r["tubes"]] == mesh.tube_names
    assert mesh.triangle_tubes.shape == (20,)
    # The data points, each exactly once.
    pts = np.concatenate([square(2, 0), square(3, 1), square(4, 2)])
    assert sorted(map(tuple, mesh.vertices)) == sorted(map(tuple, pts))


def test_two_objects_have_their_own_tubes_and_components():
    sections = [{"a": square(1, 0), "b": square(1, 0, x0=5)}, {"a": square(1, 1), "b": square(2, 1, x0=5)}]
    mesh = sdlc.compile(sections, infer="name")
    r = mesh.report
    assert r["components"] == 2 and r["genus"] == 0
    tubes = {t["name"]: t for t in r["tubes"]}
    assert tubes["a"]["volume"] == pytest.approx(1.0)
    assert tubes["b"]["volume"] == pytest.approx(frustum(1, 2, 1))
    assert [c["genus"] for c in r["component_stats"]] == [0, 0]


def test_module_mesh_is_the_command_lines_byte_for_byte(tmp_path):
    sections = [[square(2, 0)], [square(3, 1.5)], [square(2.5, 2)]]
    text = sdlc.format(sections)
    (tmp_path / "in.sdl").write_text(text)
    for enc, name in (("binary", "b"), ("ascii", "a")):
        cli = run_cli(str(tmp_path / "in.sdl"), "--infer=auto", "--ply-encoding", enc, "-o", str(tmp_path / f"cli{name}.ply"))
        assert cli.returncode == 0, cli.stderr
        mesh = sdlc.compile(sections, output=str(tmp_path / f"mod{name}.ply"), ply_encoding=enc)
        sdlc.write_ply(str(tmp_path / f"w{name}.ply"), mesh, encoding=enc)
        cli_bytes = (tmp_path / f"cli{name}.ply").read_bytes()
        assert (tmp_path / f"mod{name}.ply").read_bytes() == cli_bytes
        assert (tmp_path / f"w{name}.ply").read_bytes() == cli_bytes


def test_shipped_examples_compile_as_on_the_command_line(tmp_path):
    for example in ("tube.sdl", "bifurcation.sdl"):
        path = os.path.join(SOURCE, "examples", example)
        (stack,) = sdlc.read(path)
        mesh = sdlc.compile(stack, infer="name")
        mesh.write(str(tmp_path / "mod.obj"))
        cli = run_cli(path, "-o", str(tmp_path / "cli.obj"), "--stats")
        assert cli.returncode == 0, cli.stderr
        assert (tmp_path / "mod.obj").read_bytes() == (tmp_path / "cli.obj").read_bytes()
        assert f"genus {mesh.report['genus']}" in cli.stdout


def test_parse_and_format_round_trip_and_sections_as_arrays():
    text = "{ SECTION A 1 { CONTOUR c 3 { 0 0 0 } { 1 0 0 } { 0 1 0 } } }\n"
    stack = sdlc.parse(text, name="t.sdl")
    assert stack.name == "t.sdl" and stack.text == text
    canonical = sdlc.format(stack)
    assert sdlc.format(canonical) == canonical == sdlc.format(text)
    ((section, contours),) = stack.sections
    assert section == "A"
    ((cname, pts),) = contours
    assert cname == "c" and pts.shape == (3, 3) and pts.dtype == np.float64
    assert pts[1].tolist() == [1, 0, 0]


def test_errors_raise_compile_error_with_structured_diagnostics():
    # A count mismatch is the checker's; parse alone accepts it, compile does not.
    with pytest.raises(sdlc.CompileError) as e:
        sdlc.compile(sdlc.parse("{ SECTION S0 2\n  { CONTOUR c 3 { 0 0 0 } { 1 0 0 } { 0 1 0 } }\n}\n", name="bad.sdl"))
    (d,) = [d for d in e.value.diagnostics if d["severity"] == "error"]
    assert d["code"] == "count-mismatch"
    assert d["location"]["file"] == "bad.sdl" and d["location"]["line"] == 1 and d["location"]["column"] == 11
    assert "bad.sdl:1:11: error:" in str(e.value) and "[count-mismatch]" in str(e.value)
    with pytest.raises(sdlc.CompileError) as e:
        sdlc.parse("{ SECTION S0 1 { CONTOUR c 3 { 0 0 } } }", name="syntax.sdl")
    assert e.value.diagnostics[0]["severity"] == "error"
    assert issubclass(sdlc.CompileError, Exception)


def test_lone_contour_fails_and_slab_warns_through_diagnostics():
    with pytest.raises(sdlc.CompileError) as e:
        sdlc.compile([[square(1, 0)]])
    assert any(d["code"] == "nothing-to-mesh" for d in e.value.diagnostics)
    mesh = sdlc.compile([[square(1, 0)]], lone="slab", slab_thickness=0.5)
    assert mesh.report["volume"] == pytest.approx(0.5)
    assert mesh.report["added_vertices"] == 4
    assert any(d["code"] == "lone-slab" for d in mesh.diagnostics)


def test_stacks_pickle_so_process_pools_can_compile_them(tmp_path):
    import pickle
    from concurrent.futures import ProcessPoolExecutor

    stacks = [sdlc.parse(sdlc.format([[square(k + 1, 0)], [square(k + 2, 1)]]), name=f"s{k}") for k in range(3)]
    back = pickle.loads(pickle.dumps(stacks))
    assert [(s.name, s.text) for s in back] == [(s.name, s.text) for s in stacks]
    with ProcessPoolExecutor(max_workers=2) as pool:
        volumes = list(pool.map(compile_volume, stacks))
    assert volumes == pytest.approx([frustum(k + 1, k + 2, 1) for k in range(3)])


def compile_volume(stack):
    return sdlc.compile(stack).report["volume"]


def test_bad_arguments_are_python_errors():
    with pytest.raises(ValueError, match=r"section 1, contour 0: expected an \(n, 3\) array"):
        sdlc.compile([[square(1, 0)], [np.zeros((4, 2))]])
    with pytest.raises(ValueError, match="infer: 'guess' is not one of"):
        sdlc.compile([[square(1, 0)], [square(1, 1)]], infer="guess")
    with pytest.raises(TypeError):
        sdlc.compile(42)
    with pytest.raises(OSError):
        sdlc.read("/nonexistent/x.sdl")


def test_read_imports_every_structure_and_one_by_roi(tmp_path):
    series = tmp_path / "two.csv"
    series.write_text("# units: mm\nx,y,z,contour_id\n0,0,0,a\n2,0,0,a\n2,2,0,a\n0,0,1,a\n2,0,1,a\n2,2,1,a\n")
    (stack,) = sdlc.read(str(series))
    assert stack.units == "mm"
    one = sdlc.read(str(series), roi=stack.name.split("#")[1])
    assert one.text == stack.text
    mesh = sdlc.compile(one, output=str(tmp_path / "mod.ply"))
    cli = run_cli(str(series), "--infer=auto", "-o", str(tmp_path / "cli.ply"))
    assert cli.returncode == 0, cli.stderr
    assert (tmp_path / "mod.ply").read_bytes() == (tmp_path / "cli.ply").read_bytes()
    assert mesh.report["volume"] == pytest.approx(2.0)  # a right triangle of area 2, 1 high


def test_gil_is_released_while_compiling():
    # A long tube keeps one thread in compile; another Python thread must run meanwhile.
    theta = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    ring = np.stack([np.cos(theta), np.sin(theta), np.zeros_like(theta)], axis=1)
    sections = [[ring + [0.01 * k, 0, k]] for k in range(300)]
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=ticker)
    start = time.perf_counter()
    t.start()
    sdlc.compile(sections, infer="name", threads=1)
    end = time.perf_counter()
    stop.set()
    t.join()
    during = [x for x in ticks if start < x < end]
    # Were the GIL held, the ticker could not run at all until compile returned.
    assert end - start > 0.05
    assert len(during) >= 10


@pytest.mark.skipif(not os.path.isdir(os.path.join(SHARED, "realdata")) and os.environ.get("CI") != "true",
                    reason="../shared/realdata is absent")
def test_real_series_object_is_the_command_lines(tmp_path):
    path = os.path.join(SHARED, "realdata", "class_series.jser")
    stacks = sdlc.read(path)
    assert "d03sp12" in [s.name.split("#")[1] for s in stacks]
    mesh = sdlc.compile(sdlc.read(path, roi="d03sp12"), infer="auto", output=str(tmp_path / "mod.ply"))
    cli = run_cli(path, "--roi", "d03sp12", "--infer=auto", "-o", str(tmp_path / "cli.ply"))
    assert cli.returncode == 0, cli.stderr
    assert (tmp_path / "mod.ply").read_bytes() == (tmp_path / "cli.ply").read_bytes()
    assert mesh.report["ok"] and mesh.report["genus"] == 0


@pytest.mark.skipif("SDLC_BUILD_DIR" not in os.environ, reason="run by ctest, which says where the build is")
def test_cmake_install_puts_an_importable_module_under_the_prefix(tmp_path):
    inst = subprocess.run([os.environ["SDLC_CMAKE"], "--install", os.environ["SDLC_BUILD_DIR"], "--prefix", str(tmp_path)],
                          capture_output=True, text=True)
    assert inst.returncode == 0, inst.stderr
    site = tmp_path / os.environ["SDLC_PYTHON_SITE"]
    code = "import sdlc, numpy as np; print(sdlc.__file__); " \
           "t = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float); " \
           "print(sdlc.compile([[t], [t + [0, 0, 1]]]).report['ok'])"
    env = dict(os.environ, PYTHONPATH=str(site))
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith(str(site)) and run.stdout.endswith("True\n")
    # DICOM goes through the module installed beside it: this file reaches
    # DICOM's reader, which refuses it.
    (tmp_path / "junk.dcm").write_text("not DICOM\n")
    code = "import sdlc\ntry:\n    sdlc.read('junk.dcm')\nexcept Exception as e:\n    print(e)"
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=tmp_path)
    assert "cannot read as DICOM" in run.stdout + run.stderr and "DICOM module" not in run.stdout + run.stderr
