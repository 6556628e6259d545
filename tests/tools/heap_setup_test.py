#!/usr/bin/env python3
"""sdlc on a large input sets up glibc's heap (compiler/heap_setup.hpp): it
takes arrays to 32 MiB from the heap and keeps 8 MiB of its free top, and executes
itself again with glibc's huge-page heap. The mesh and the diagnostics are
the same bytes as with SDLC_HUGE_PAGES=0 and with SDLC_HEAP=glibc (glibc's
heap as it comes), and --time-passes says which heap ran.

    heap_setup_test.py --sdlc build/sdlc

Where the machine's THP mode is not `madvise`, its free memory is too
fragmented, or the binary has a sanitizer's heap (--sanitizer-heap), the
default run must run as started (no glibc.malloc.hugetlb); under a
sanitizer's heap no thresholds are set either.
"""

import argparse
import math
import os
import subprocess
import sys
import tempfile

HUGE = "heap on huge pages (glibc.malloc.hugetlb=1)"
THRESHOLDS = "; 32 MiB arrays and less from the heap, 8 MiB of its free top kept"


def wavy_tube(sections=400, points=120):
    lines = []
    for s in range(sections):
        lines.append(f"{{ SECTION S{s} 1")
        lines.append(f"  {{ CONTOUR t {points}")
        for i in range(points):
            a = 2 * math.pi * i / points
            r = 10 + 2 * math.sin(3 * a + s * 0.05)
            lines.append(f"    {{ {r * math.cos(a) + math.sin(s * 0.02):.4f} {r * math.sin(a):.4f} {s * 0.5} }}")
        lines.append("  }")
        lines.append("}")
    return "\n".join(lines) + "\n"


def thp_mode():
    try:
        with open("/sys/kernel/mm/transparent_hugepage/enabled") as f:
            line = f.read()
        return line[line.index("[") + 1:line.index("]")]
    except (OSError, ValueError):
        return ""


def free_huge_bytes():
    """Free memory in blocks of 2 MB or more, as compiler/heap_setup.cpp reads it."""
    total = 0
    try:
        with open("/proc/buddyinfo") as f:
            for line in f:
                counts = line.split("zone", 1)[1].split()[1:] if "zone" in line else []
                total += sum(int(n) * (4096 << k) for k, n in enumerate(counts) if k >= 9)
    except OSError:
        pass
    return total


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sdlc", required=True)
    ap.add_argument("--sanitizer-heap", action="store_true", help="the binary was built with a sanitizer")
    args = ap.parse_args()
    sdlc = os.path.abspath(args.sdlc)
    ok = True
    with tempfile.TemporaryDirectory(prefix="sdlc-heap-") as tmp:
        src = os.path.join(tmp, "tube.sdl")
        with open(src, "w") as f:
            f.write(wavy_tube())
        assert os.path.getsize(src) >= 1 << 20, "the input must be large enough to be worth huge pages"
        runs = {}
        for name, extra in (("default", {}), ("off", {"SDLC_HUGE_PAGES": "0"}), ("glibc", {"SDLC_HEAP": "glibc"})):
            env = {k: v for k, v in os.environ.items() if k not in ("GLIBC_TUNABLES", "LD_PRELOAD",
                                                                   "SDLC_HUGE_PAGES", "SDLC_HEAP")}
            env.update(extra)
            out = os.path.join(tmp, name + ".ply")
            r = subprocess.run([sdlc, src, "-o", out, "--time-passes"], env=env, capture_output=True, text=True)
            with open(out, "rb") as f:
                ply = f.read()
            diags = "\n".join(l for l in r.stderr.splitlines() if "time per phase" not in l and not l.startswith("  "))
            runs[name] = (r.returncode, ply, diags, r.stderr)
        for other in ("off", "glibc"):
            if runs["default"][:3] != runs[other][:3]:
                print(f"heap_setup_test: the outputs differ between the default heap and {other}")
                ok = False
        for other in ("off", "glibc"):
            if HUGE in runs[other][3]:
                print(f"heap_setup_test: {other} still ran on huge pages:\n" + runs[other][3][:400])
                ok = False
        if THRESHOLDS in runs["glibc"][3]:
            print("heap_setup_test: SDLC_HEAP=glibc still set the thresholds:\n" + runs["glibc"][3][:400])
            ok = False
        if (THRESHOLDS in runs["default"][3]) == args.sanitizer_heap:
            print(f"heap_setup_test: sanitizer heap {args.sanitizer_heap}; the default run said:\n" +
                  runs["default"][3][:400])
            ok = False
        expect_huge = thp_mode() == "madvise" and not args.sanitizer_heap and \
            free_huge_bytes() >= 16 * os.path.getsize(src)
        got_huge = HUGE in runs["default"][3]
        if expect_huge != got_huge:
            print(f"heap_setup_test: THP mode {thp_mode()!r}, sanitizer heap {args.sanitizer_heap}; "
                  "the default run said:\n" + runs["default"][3][:400])
            ok = False
    if ok:
        print("heap_setup_test: ok: same mesh and diagnostics; default heap " +
              ("on huge pages" if got_huge else "as started") + (", thresholds set" if not args.sanitizer_heap else ""))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
