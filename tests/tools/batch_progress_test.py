#!/usr/bin/env python3
"""`sdlc SERIES --all` draws a progress bar on standard error only when it is
a terminal: run once under script(1), which gives it one, and once into a
pipe.

    batch_progress_test.py --sdlc build/sdlc

Exits 77 (skipped) with a notice when script(1) (util-linux) is missing,
except under CI=true, where that is a failure.
"""

import argparse
import os
import shlex
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from shard_recipe_test import series  # noqa: E402

BAR = "\r\033[K["


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sdlc", required=True)
    args = ap.parse_args()
    if shutil.which("script") is None:
        if os.environ.get("CI") == "true":
            print("batch_progress_test: script(1) is missing under CI=true")
            return 1
        print("batch_progress_test: SKIPPED: script(1) from util-linux is not installed")
        return 77
    sdlc = os.path.abspath(args.sdlc)
    with tempfile.TemporaryDirectory(prefix="sdlc-progress-") as tmp:
        with open(os.path.join(tmp, "series.jser"), "w") as f:
            f.write(series())
        command = [sdlc, "series.jser", "--all", "-o", "out/"]
        # Bytes: text mode would turn the bar's \r into \n.
        tty = subprocess.run(["script", "-qec", shlex.join(command), "/dev/null"], cwd=tmp, capture_output=True,
                             stdin=subprocess.DEVNULL)
        pipe = subprocess.run(command, cwd=tmp, capture_output=True)
    tty_out, pipe_err = tty.stdout.decode(), pipe.stderr.decode()
    ok = True
    if BAR not in tty_out or "] 11/11 objects, 1 failed" not in tty_out:
        print("no progress bar on a terminal:\n" + repr(tty_out[-400:]))
        ok = False
    if "\033[K" in pipe_err or "objects, 1 failed" in pipe_err:
        print("a progress bar into a pipe:\n" + repr(pipe_err[-400:]))
        ok = False
    if "10 of 11 objects compiled; 1 failed: lone" not in pipe_err:
        print("the summary line is missing:\n" + pipe_err)
        ok = False
    if ok:
        print("batch_progress_test: ok: a bar on a terminal, none into a pipe")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
