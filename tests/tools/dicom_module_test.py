#!/usr/bin/env python3
"""sdlc starts without DCMTK: the RTSTRUCT reader is the module sdlc-dicom.so
beside the binary (compiler/import/dicom/plugin.hpp), opened on the first
DICOM file.

    dicom_module_test.py --sdlc build/sdlc --module build/sdlc-dicom.so

A copy of sdlc alone in a folder compiles SDL, and refuses a .dcm with an
error that names the missing module; with the module copied beside it, the
same file reaches DICOM's reader, which refuses it as not DICOM.
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile

SDL = """{ SECTION S0 1 { CONTOUR c 3 { 0 0 0 } { 1 0 0 } { 0 1 0 } } }
{ SECTION S1 1 { CONTOUR c 3 { 0 0 1 } { 1 0 1 } { 0 1 1 } } }
"""
MISSING = "reading DICOM needs sdlc's DICOM module: sdlc-dicom.so is not beside sdlc"


def run(*args):
    return subprocess.run(args, capture_output=True, text=True, timeout=60)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sdlc", required=True)
    ap.add_argument("--module", required=True)
    a = ap.parse_args()
    failures = []

    def check(ok, what, r):
        if not ok:
            failures.append(f"{what}\n  exit {r.returncode}\n  stderr: {r.stderr.strip()}")

    linked = run("ldd", a.sdlc)
    if linked.returncode == 0:
        check("dcmdata" not in linked.stdout, "sdlc is linked with DCMTK", linked)

    with tempfile.TemporaryDirectory() as d:
        alone = os.path.join(d, "bin")
        os.mkdir(alone)
        sdlc = os.path.join(alone, "sdlc")
        shutil.copy2(a.sdlc, sdlc)
        src, junk = os.path.join(d, "two.sdl"), os.path.join(d, "junk.dcm")
        with open(src, "w") as f:
            f.write(SDL)
        with open(junk, "w") as f:
            f.write("this is not a DICOM file\n")

        r = run(sdlc, src, "-o", os.path.join(d, "two.ply"))
        check(r.returncode == 0, "sdlc alone does not compile SDL", r)
        r = run(sdlc, "import", junk, "-o", os.path.join(d, "out_{}.sdl"))
        check(r.returncode != 0 and MISSING in r.stderr and "[import-error]" in r.stderr,
              "sdlc alone does not say that the DICOM module is missing", r)

        shutil.copy2(a.module, os.path.join(alone, "sdlc-dicom.so"))
        r = run(sdlc, "import", junk, "-o", os.path.join(d, "out_{}.sdl"))
        check(r.returncode != 0 and "DICOM module" not in r.stderr and "junk.dcm" in r.stderr,
              "with the module beside it, sdlc does not read the file as DICOM", r)

    for f in failures:
        print("FAIL:", f)
    print("dicom_module: ok" if not failures else f"dicom_module: {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
