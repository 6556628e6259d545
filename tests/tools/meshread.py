#!/usr/bin/env python3
"""An independent reader of PLY (ASCII, binary little/big endian) and OBJ.

Shares no code with sdlc's C++ readers, so a test that runs both on sdlc's
output catches a writer and reader that agree on the same mistake.

    meshread.py FILE [--check]      (FILE may be - for standard input)

prints `vertices N faces M`. With --check it also verifies that every face
index is in range and every undirected edge is used by exactly two faces that
traverse it in opposite directions; it exits 1 when that fails, 2 when the
file cannot be read. Standard library only.
"""

import argparse
import struct
import sys

PLY_TYPES = {
    "char": "b", "int8": "b", "uchar": "B", "uint8": "B",
    "short": "h", "int16": "h", "ushort": "H", "uint16": "H",
    "int": "i", "int32": "i", "uint": "I", "uint32": "I",
    "float": "f", "float32": "f", "double": "d", "float64": "d",
}
INTEGER_CODES = set("bBhHiI")


class ReadError(Exception):
    pass


def read_ply(data):
    """Returns (vertex_count, faces) where faces is a list of index lists."""
    pos = 0
    lines = []
    while True:
        end = data.find(b"\n", pos)
        if end < 0:
            raise ReadError("the header has no end_header line")
        line = data[pos:end].decode("ascii", "replace").strip()
        pos = end + 1
        lines.append(line)
        if line == "end_header":
            break
    if not lines or lines[0] != "ply":
        raise ReadError("line 1: not a PLY file")
    fmt = None
    elements = []  # [name, count, [(name, code, count_code or None)]]
    for number, line in enumerate(lines[1:-1], start=2):
        words = line.split()
        if not words or words[0] in ("comment", "obj_info"):
            continue
        if words[0] == "format":
            if len(words) != 3:
                raise ReadError("line %d: bad format line" % number)
            fmt = words[1]
        elif words[0] == "element":
            if len(words) != 3 or not words[2].isdigit():
                raise ReadError("line %d: bad element line" % number)
            elements.append([words[1], int(words[2]), []])
        elif words[0] == "property":
            if not elements:
                raise ReadError("line %d: property before any element" % number)
            try:
                if words[1] == "list":
                    prop = (words[4], PLY_TYPES[words[3]], PLY_TYPES[words[2]])
                else:
                    prop = (words[2], PLY_TYPES[words[1]], None)
            except (IndexError, KeyError):
                raise ReadError("line %d: bad property line" % number)
            elements[-1][2].append(prop)
        else:
            raise ReadError("line %d: unknown header keyword %r" % (number, words[0]))
    if fmt not in ("ascii", "binary_little_endian", "binary_big_endian"):
        raise ReadError("unknown or missing format %r" % fmt)

    vertex_count = 0
    faces = []
    if fmt == "ascii":
        tokens = data[pos:].split()
        at = 0

        def value(code):
            nonlocal at
            if at >= len(tokens):
                raise ReadError("the file ends too early")
            text = tokens[at].decode("ascii", "replace")
            at += 1
            try:
                return int(text) if code in INTEGER_CODES else float(text)
            except ValueError:
                raise ReadError("bad number %r" % text)

        def values(code, n):
            return [value(code) for _ in range(n)]
    else:
        order = "<" if fmt == "binary_little_endian" else ">"
        at = pos

        def value(code):
            nonlocal at
            size = struct.calcsize(code)
            if at + size > len(data):
                raise ReadError("the file ends too early, at byte %d" % at)
            (v,) = struct.unpack_from(order + code, data, at)
            at += size
            return v

        def values(code, n):
            nonlocal at
            size = struct.calcsize(code) * n
            if at + size > len(data):
                raise ReadError("the file ends too early, at byte %d" % at)
            items = list(struct.unpack_from("%s%d%s" % (order, n, code), data, at))
            at += size
            return items

    for name, count, props in elements:
        if name == "vertex":
            vertex_count = count
        for _ in range(count):
            for prop_name, code, count_code in props:
                if count_code is None:
                    value(code)
                    continue
                n = value(count_code)
                if n < 0:
                    raise ReadError("negative list length")
                items = values(code, n)
                if name == "face" and prop_name in ("vertex_indices", "vertex_index"):
                    faces.append(items)
    rest = tokens[at:] if fmt == "ascii" else data[at:]
    if rest:
        raise ReadError("unexpected data after the last element")
    return vertex_count, faces


def read_obj(text):
    vertex_count = 0
    faces = []
    for number, line in enumerate(text.splitlines(), start=1):
        words = line.split("#", 1)[0].split()
        if not words:
            continue
        if words[0] == "v":
            if len(words) < 4:
                raise ReadError("line %d: a vertex needs three coordinates" % number)
            try:
                [float(w) for w in words[1:]]
            except ValueError:
                raise ReadError("line %d: bad coordinate" % number)
            vertex_count += 1
        elif words[0] == "f":
            face = []
            for ref in words[1:]:
                try:
                    i = int(ref.split("/")[0])
                except ValueError:
                    raise ReadError("line %d: bad vertex reference %r" % (number, ref))
                if i == 0:
                    raise ReadError("line %d: index 0" % number)
                face.append(i - 1 if i > 0 else vertex_count + i)
            faces.append(face)
    return vertex_count, faces


def check(vertex_count, faces):
    """Returns a list of problems (empty when closed and consistently oriented)."""
    problems = []
    directed = {}
    for f, face in enumerate(faces):
        if len(face) < 3:
            problems.append("face %d has %d vertices" % (f, len(face)))
            continue
        for i in face:
            if not 0 <= i < vertex_count:
                problems.append("face %d uses vertex %d of %d" % (f, i, vertex_count))
        for k in range(len(face)):
            a, b = face[k], face[(k + 1) % len(face)]
            if a == b:
                problems.append("face %d repeats vertex %d" % (f, a))
            directed.setdefault((a, b), []).append(f)
    seen = set()
    for (a, b), users in directed.items():
        key = (min(a, b), max(a, b))
        if key in seen or a == b:
            continue
        seen.add(key)
        forward = len(directed.get((a, b), []))
        backward = len(directed.get((b, a), []))
        if forward + backward != 2:
            problems.append("edge %d-%d is used by %d faces" % (key[0], key[1], forward + backward))
        elif forward != 1:
            problems.append("edge %d-%d is traversed the same way by both faces" % key)
    return problems


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("file")
    parser.add_argument("--check", action="store_true",
                        help="verify indices and that the surface is closed and oriented")
    args = parser.parse_args(argv)
    try:
        if args.file == "-":
            data = sys.stdin.buffer.read()
        else:
            with open(args.file, "rb") as f:
                data = f.read()
        if data.startswith(b"ply"):
            vertex_count, faces = read_ply(data)
        else:
            vertex_count, faces = read_obj(data.decode("utf-8", "replace"))
    except (OSError, ReadError) as e:
        print("meshread: %s: %s" % (args.file, e), file=sys.stderr)
        return 2
    print("vertices %d faces %d" % (vertex_count, len(faces)))
    if args.check:
        problems = check(vertex_count, faces)
        for p in problems[:20]:
            print("meshread: %s: %s" % (args.file, p), file=sys.stderr)
        if len(problems) > 20:
            print("meshread: %s: ... %d problems in all" % (args.file, len(problems)), file=sys.stderr)
        if problems:
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
