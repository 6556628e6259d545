#!/usr/bin/env python3
"""Runs the README's GNU parallel recipe for --shard as written and checks
that the merged measurements.csv, and every mesh, are byte for byte what one
`sdlc SERIES --all` run writes.

    shard_recipe_test.py --sdlc build/sdlc --readme README.md

The series is generated (a PyReconstruct .jser of eleven objects, one of
which fails), so the test needs nothing beside the repository. Without GNU
parallel it exits 77 (skipped) with a notice, except under CI=true, where
that is a failure.
"""

import argparse
import filecmp
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

MARKER = "<!-- shard recipe: run as written by tests/tools/shard_recipe_test.py -->"


def recipe(readme):
    text = open(readme, encoding="utf-8").read()
    m = re.search(re.escape(MARKER) + r"\n```sh\n(.*?)```", text, re.S)
    if not m:
        sys.exit(f"{readme}: no shell block after the marker {MARKER}")
    return m.group(1)


def series():
    """Eleven squares stacked over three sections, one traced in one section only."""
    def square(x0, size):
        return {"x": [x0, x0 + size, x0 + size, x0], "y": [0, 0, size, size], "closed": True, "negative": False}

    names = [f"obj{i:02d}" for i in range(10)] + ["lone"]
    doc = {"s.ser": {"sections": {str(k): f"s.{k}" for k in (1, 2, 3)}, "alignment": "default"}}
    for k in (1, 2, 3):
        contours = {}
        for i, name in enumerate(names):
            if name == "lone" and k != 2:
                continue
            contours[name] = [square(10 * i, 3 + k + i % 3)]
        doc[f"s.{k}"] = {"thickness": 0.05, "tforms": {"default": [1, 0, 0, 0, 1, 0]}, "contours": contours}
    return json.dumps(doc)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sdlc", required=True)
    ap.add_argument("--readme", required=True)
    args = ap.parse_args()
    if shutil.which("parallel") is None:
        if os.environ.get("CI") == "true":
            print("shard_recipe_test: GNU parallel is missing under CI=true (scripts/install-deps.sh installs it)")
            return 1
        print("shard_recipe_test: SKIPPED: GNU parallel is not installed (apt-get install parallel)")
        return 77
    sdlc = os.path.abspath(args.sdlc)
    commands = recipe(args.readme)
    with tempfile.TemporaryDirectory(prefix="sdlc-shard-") as tmp:
        with open(os.path.join(tmp, "series.jser"), "w") as f:
            f.write(series())
        whole = subprocess.run([sdlc, "series.jser", "--all", "-o", "whole/"], cwd=tmp, capture_output=True, text=True)
        if whole.returncode != 1 or "10 of 11 objects compiled; 1 failed: lone" not in whole.stderr:
            print("the whole run did not fail on 'lone' alone:\n" + whole.stderr)
            return 1
        # The recipe as written, with `sdlc` the binary under test.
        bindir = os.path.join(tmp, "bin")
        os.mkdir(bindir)
        os.symlink(sdlc, os.path.join(bindir, "sdlc"))
        env = dict(os.environ, PATH=bindir + os.pathsep + os.environ.get("PATH", ""))
        run = subprocess.run(["bash", "-c", commands], cwd=tmp, env=env, capture_output=True, text=True)
        print(run.stderr, end="")
        ok = True
        merged, expected = os.path.join(tmp, "out", "measurements.csv"), os.path.join(tmp, "whole", "measurements.csv")
        if not os.path.exists(merged) or not filecmp.cmp(merged, expected, shallow=False):
            print("the merged measurements.csv differs from the whole run's:")
            print(open(merged).read() if os.path.exists(merged) else "(missing)")
            print(open(expected).read())
            ok = False
        meshes = sorted(f for f in os.listdir(os.path.join(tmp, "whole")) if f.endswith(".ply"))
        if len(meshes) != 10:
            print(f"the whole run wrote {len(meshes)} meshes, not 10")
            ok = False
        for name in meshes:
            shard_mesh = os.path.join(tmp, "out", name)
            if not os.path.exists(shard_mesh) or not filecmp.cmp(os.path.join(tmp, "whole", name), shard_mesh,
                                                                 shallow=False):
                print(f"{name}: the shard's mesh differs from the whole run's")
                ok = False
        if ok:
            print(f"shard_recipe_test: ok: 4 shards by GNU parallel merge into the whole table; {len(meshes)} meshes equal")
        return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
