#!/usr/bin/env python3
"""Writes the generated golden cases of this folder (run from anywhere).

Stacks of contours with holes: a hollow cylinder, an open cup, a flat torus,
a cell with two organelles, a lung-like stack whose airways come and go, a
hole that splits, and the same kind of stacks on tilted and on non-parallel
section planes. The RUN lines print short summaries (the checker's report).
"""
import math
import pathlib

HERE = pathlib.Path(__file__).resolve().parent
STATS = [
    "% RUN: sdlc %s -Wno-nested-contour --emit=none --stats",
    "% RUN: sdlc %s -Wno-nested-contour --emit=ply -o - | python3 ../tools/meshread.py --check -",
]


def circle(n, r, cx=0.0, cy=0.0, a=None):
    a = r if a is None else a
    return [(cx + a * math.cos(2 * math.pi * i / n), cy + r * math.sin(2 * math.pi * i / n)) for i in range(n)]


def flat(z):
    return lambda x, y: (x, y, z)


def tilted(z, angle=math.radians(25)):
    # The whole stack turned about the x axis: parallel planes, not z = const.
    c, s = math.cos(angle), math.sin(angle)
    return lambda x, y: (x, c * y - s * z, s * y + c * z)


def fan(k, step=1 / 30, pivot=30.0):
    # Oblique re-slicing: section k's plane turned by k * step about the
    # line y = -pivot, z = 0, which lies outside every contour.
    t = k * step
    return lambda x, y: (x, (pivot + y) * math.cos(t) - pivot, (pivot + y) * math.sin(t))


def fmt(v):
    s = f"{v:.4f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def write(name, comment, sections, runs=STATS):
    """sections: list of (place, [(name, ring, extra lines)])."""
    out = list(runs) + ["% " + line for line in comment.strip().splitlines()]
    for k, (place, contours) in enumerate(sections):
        out.append(f"{{ SECTION S{k} {len(contours)}")
        for cname, ring, extra in contours:
            pts = [place(x, y) for x, y in ring]
            out.append(f"  {{ CONTOUR {cname} {len(pts)}")
            line = "   "
            for p in pts:
                item = " { " + " ".join(fmt(c) for c in p) + " }"
                if len(line) + len(item) > 100:
                    out.append(line)
                    line = "   "
                line += item
            out.append(line)
            out.extend("    " + e for e in extra)
            out.append("  }")
        out.append("}")
    (HERE / name).write_text("\n".join(out) + "\n", encoding="utf-8")


def annulus(place, n_out=24, r_out=2.0, n_in=16, r_in=1.0):
    return (place, [("wall", circle(n_out, r_out), []), ("bore", circle(n_in, r_in), [])])


write("hollow_cylinder.sdl", """
A hollow cylinder: four annuli, the bore tiled bore to bore, facing into
the bore; both ends capped with annuli. One component, genus 1.
""", [annulus(flat(z)) for z in range(4)])

write("open_cup.sdl", """
An open cup: a floor disc, then three annuli. The cavity begins above the
floor (its cap closes it from below) and opens at the rim. Genus 0.
""", [(flat(0), [("wall", circle(24, 2.0), [])])] + [annulus(flat(z)) for z in range(1, 4)])


def torus_section(z, R=3.0, r=1.0):
    h = math.sqrt(r * r - z * z)
    return (flat(z), [("ring", circle(32, R + h), []), ("middle", circle(24, R - h), [])])


write("flat_torus.sdl", """
A torus (R = 3, r = 1) cut by planes z = const: each section is an annulus
of radii R +- sqrt(r^2 - z^2). Genus 1.
""", [torus_section(z) for z in (-0.8, -0.4, 0.0, 0.4, 0.8)])


def cell_section(k):
    cs = [("membrane", circle(24, 4.0), [])]
    if 1 <= k <= 5:
        cs.append(("cytoplasm", circle(24, 3.6), []))
    if 2 <= k <= 4:
        cs.append(("nucleus", circle(12, 1.0, -1.6, 0.0), []))
        cs.append(("vacuole", circle(10, 0.8, 1.6, 0.4), []))
    return (flat(k), cs)


write("cell.sdl", """
A cell: a membrane around a closed cavity (the cytoplasm, a hole from S1 to
S5) holding two organelles (islands in the hole, S2 to S4), each its own
solid. Four surfaces: the membrane's outside and inside, and two organelles.
""", [cell_section(k) for k in range(7)])


AIRWAYS = [  # name, centre, radius, first and last section
    ("a", (-1.5, 0.0), 0.5, 1, 3),
    ("b", (1.2, 1.0), 0.6, 2, 6),
    ("c", (1.0, -1.4), 0.4, 4, 5),
    ("d", (-0.6, 1.8), 0.3, 5, 6),
]


def lung_section(k, place):
    cs = [("lung", circle(32, 3.2, a=4.0), [])]
    for name, (cx, cy), r, first, last in AIRWAYS:
        if first <= k <= last:
            cs.append((name, circle(10, r + 0.05 * (k - first), cx, cy), []))
    return (place, cs)


LUNG = """
A lung-like stack: an elliptical outline over eight sections with small
airways (holes) that appear and vanish, each a closed cavity capped at both
ends. One outer surface and four cavities.
"""
write("lung.sdl", LUNG, [lung_section(k, flat(0.8 * k)) for k in range(8)])
write("lung_tilted.sdl", LUNG + "The same stack turned 25 degrees about the x axis.",
      [lung_section(k, tilted(0.8 * k)) for k in range(8)])
write("lung_oblique.sdl", LUNG + "Re-sliced on non-parallel planes: section k turned by k/30 rad about the line\n"
      "y = -30, z = 0, outside the contours.", [lung_section(k, fan(k, step=0.8 / 30)) for k in range(8)])
write("hollow_cylinder_oblique.sdl", """
The hollow cylinder bent round: annuli on planes that fan about a line
outside them (non-parallel sections). Genus 1.
""", [annulus(fan(k)) for k in range(5)])


def split_section(k):
    cs = [("block", circle(28, 4.0, a=5.0), [])]
    if k <= 1:
        cs.append(("duct", circle(16, 1.2, 0.0, 0.0, a=2.4), []))
    else:
        cs.append(("duct", circle(10, 0.8, -1.6, 0.0), ["{ ADJPREV { branch } }"] if k == 2 else []))
        cs.append(("branch", circle(10, 0.8, 1.6, 0.0), []))
    return (flat(k), cs)


write("hole_split.sdl", """
A hole that splits: one duct in S0 and S1, two in S2 and S3, joined toward
S1 by the bridge in S2/duct (branching for holes: a composite of the two
holes, the canyon between them facing into the duct). Genus 2.
""", [split_section(k) for k in range(4)])


def c_shape(n=24, r_out=2.0, r_in=1.0, gap=0.5):
    # An annulus cut open on the +x side: outer arc, then inner arc back.
    a0, a1 = gap, 2 * math.pi - gap
    outer = [(r_out * math.cos(a0 + (a1 - a0) * i / (n - 1)), r_out * math.sin(a0 + (a1 - a0) * i / (n - 1)))
             for i in range(n)]
    inner = [(r_in * math.cos(a1 - (a1 - a0) * i / (n // 2 - 1)), r_in * math.sin(a1 - (a1 - a0) * i / (n // 2 - 1)))
             for i in range(n // 2)]
    return outer + inner


write("c_above_annulus.sdl", """
A hole that opens to the outside between two sections: a C-shaped contour
above an annulus. Named apart from the hole, the C is tiled to the annulus's
outer contour and the hole is capped where it ends, in S1: supported.
""", [annulus(flat(0)), annulus(flat(1)), (flat(2), [("wall", c_shape(), [])])])

write("fail_hole_opens.sdl", """
The same C above the annulus, but a bridge joins the hole to the outer
contour to say that it opens there: not implemented.
""", [annulus(flat(0)), (flat(1), [("wall", circle(24, 2.0), ["{ ADJNEXT { bore } }"]),
                                   ("bore", circle(16, 1.0), [])]),
      (flat(2), [("wall", c_shape(), [])])],
      runs=["% RUN: sdlc %s -Wno-nested-contour --emit=none"])

write("fail_hole_named_outside.sdl", """
A hole named like a contour of the next section that is not a hole: the
hole would open to the outside between the sections; not implemented.
""", [annulus(flat(0)), (flat(1), [("wall", circle(24, 2.0), []), ("bore", circle(16, 1.0, 5.0), [])]),
      ],
      runs=["% RUN: sdlc %s -Wno-nested-contour --emit=none"])
