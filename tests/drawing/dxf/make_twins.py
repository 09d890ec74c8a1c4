#!/usr/bin/python3
# Writes DXF test parts with ezdxf (Debian python3-ezdxf) and, for each, its SVG twin: the same outlines as one
# even-odd path, taken from ezdxf's own geometry (ezdxf.path), so the twin does not share VEPRO's DXF code.
# Usage: make_twins.py OUT_DIR   (writes NAME.dxf and NAME.svg for every part below)
import math
import os
import sys

import ezdxf
from ezdxf import path as ezpath
from ezdxf.disassemble import recursive_decompose

out_dir = sys.argv[1]


def make_path(entity):
    """ezdxf's path of an entity, circles and ellipses in 64 Bézier pieces (4 would miss by 2.7e-4 of the radius)."""
    return ezpath.make_path(entity, segments=16)
os.makedirs(out_dir, exist_ok=True)


def svg_path(loops, height, scale):
    """Closed ezdxf paths to SVG path data: y flipped at `height` (drawing units), times `scale` (mm per unit)."""
    def xy(v):
        return f"{v.x * scale:.9f} {(height - v.y) * scale:.9f}"

    d = []
    for loop in loops:
        d.append("M " + xy(loop.start))
        for c in loop.commands():
            if c.type == ezpath.Command.LINE_TO:
                d.append("L " + xy(c.end))
            elif c.type == ezpath.Command.CURVE3_TO:
                d.append("Q " + xy(c.ctrl) + " " + xy(c.end))
            elif c.type == ezpath.Command.CURVE4_TO:
                d.append("C " + xy(c.ctrl1) + " " + xy(c.ctrl2) + " " + xy(c.end))
            else:
                d.append("M " + xy(c.end))
        d.append("Z")
    return " ".join(d)


def write(name, doc, loops, width, height, scale=1.0):
    """The DXF as ezdxf saves it, and the twin SVG of `loops` in a width x height (drawing units) viewport."""
    doc.saveas(os.path.join(out_dir, name + ".dxf"))
    w, h = width * scale, height * scale
    with open(os.path.join(out_dir, name + ".svg"), "w") as f:
        f.write(f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}mm" height="{h}mm" viewBox="0 0 {w} {h}">\n'
                f'<path fill-rule="evenodd" d="{svg_path(loops, height, scale)}"/>\n</svg>\n')


def chained(*pieces):
    """One closed outline from entity paths given in order; (path, True) is walked backwards."""
    loop = None
    for p, backwards in pieces:
        p = p.reversed() if backwards else p
        loop = p if loop is None else loop
        if loop is not p:
            loop.append_path(p)
    return loop


# plate: a 120 x 80 plate of four loose LINEs (out of order, one reversed, one 4 µm short of its neighbour), a
# CIRCLE hole with a square island in it, a slot of a closed LWPOLYLINE with bulges; a stray LINE (open, reported),
# circles on a frozen and on an off layer and a TEXT, none of which is part of the region.
doc = ezdxf.new("R2010")
doc.header["$INSUNITS"] = 4
msp = doc.modelspace()
doc.layers.add("FROZEN").freeze()
doc.layers.add("HIDDEN").off()
bottom = msp.add_line((0, 0), (120, 0))
top = msp.add_line((0, 80), (120, 80))  # drawn left to right: walked backwards in the outline
left = msp.add_line((0, 80), (0, 0.004))
right = msp.add_line((120, 0), (120, 80))
hole = msp.add_circle((30, 40), 12)
island = msp.add_lwpolyline([(26, 36), (34, 36), (34, 44), (26, 44)], close=True)
slot = msp.add_lwpolyline([(60, 22, 0, 0, 0), (90, 22, 0, 0, 1), (90, 38, 0, 0, 0), (60, 38, 0, 0, 1)], format="xyseb", close=True)
msp.add_line((5, 5), (15, 5))
msp.add_circle((100, 60), 5, dxfattribs={"layer": "FROZEN"})
msp.add_circle((100, 20), 5, dxfattribs={"layer": "HIDDEN"})
msp.add_text("PLATE", dxfattribs={"height": 5}).set_placement((70, 60))
entities = list(msp)
for e in (top, right, bottom, left):  # the file lists them out of order
    msp.unlink_entity(e)
for e in (top, left, right, bottom):
    msp.add_entity(e)
outline = chained((make_path(bottom), False), (make_path(right), False), (make_path(top), True),
                  (make_path(left), False))
write("plate", doc, [outline] + [make_path(e) for e in (hole, island, slot)], 120, 80)

# curves: half an ellipse closed by a LINE, a rotated full ELLIPSE, a closed 2D POLYLINE with a bulge, a clamped cubic SPLINE closing on itself and a
# rational quadratic SPLINE that is exactly a circle of radius 5 (its twin is a CIRCLE).
doc = ezdxf.new("R2010")
doc.header["$INSUNITS"] = 4
msp = doc.modelspace()
arc = msp.add_ellipse((50, 0), major_axis=(50, 0), ratio=0.6, start_param=0, end_param=math.pi)
base = msp.add_line((0, 0), (100, 0))
oval = msp.add_ellipse((50, 12), major_axis=(0, 8), ratio=0.5)
blob = msp.add_open_spline([(20, 5), (30, 5), (32, 12), (25, 18), (18, 12), (20, 5)], degree=3)
w = math.sqrt(0.5)
circle_points = [(80, 10), (80, 15), (75, 15), (70, 15), (70, 10), (70, 5), (75, 5), (80, 5), (80, 10)]
msp.add_rational_spline(circle_points, [1, w, 1, w, 1, w, 1, w, 1], degree=2, knots=[0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4])
tab = msp.add_polyline2d([(58, 3, 0, 0, 0), (66, 3, 0, 0, 0.5), (66, 9, 0, 0, 0), (58, 9, 0, 0, 0)], format="xyseb", close=True)
scratch = ezdxf.new().modelspace()
write("curves", doc, [chained((make_path(arc), False), (make_path(base), False)), make_path(oval),
                      make_path(blob), make_path(scratch.add_circle((75, 10), 5)), make_path(tab)], 100, 32)

# blocks: block PEG (a triangle and a circle on layer 0), block PAIR of two PEGs (one rotated), inserted rotated and
# scaled, mirrored, on a layer (PEG's layer-0 entities take it), as a 2 x 3 array, and once on a frozen layer.
doc = ezdxf.new("R2010")
doc.header["$INSUNITS"] = 4
doc.layers.add("PARTS")
doc.layers.add("FROZEN").freeze()
msp = doc.modelspace()
peg = doc.blocks.new("PEG", base_point=(0, 0))
peg.add_lwpolyline([(0, 0), (6, 0), (0, 3)], close=True)
peg.add_circle((3, 8), 1.5)
pair = doc.blocks.new("PAIR", base_point=(5, 0))
pair.add_blockref("PEG", (0, 0))
pair.add_blockref("PEG", (12, 0), dxfattribs={"rotation": 90})
msp.add_lwpolyline([(0, 0), (100, 0), (100, 70), (0, 70)], close=True)
msp.add_blockref("PAIR", (20, 20), dxfattribs={"rotation": 30, "xscale": 1.5, "yscale": 1.5})
msp.add_blockref("PAIR", (75, 30), dxfattribs={"rotation": -15, "xscale": -1, "yscale": 1})
msp.add_blockref("PEG", (40, 45), dxfattribs={"layer": "PARTS", "xscale": 2, "yscale": 2})
msp.add_blockref("PEG", (70, 55), dxfattribs={"layer": "FROZEN"})
msp.add_blockref("PEG", (8, 50)).grid(size=(2, 3), spacing=(10, 8))  # 2 rows 10 apart, 3 columns 8 apart
loops = []
for e in recursive_decompose(e for e in msp if e.dxf.layer != "FROZEN"):
    if e.dxftype() in ("CIRCLE", "LWPOLYLINE"):
        loops.append(make_path(e))
write("blocks", doc, loops, 100, 70)

# units: the same 2 x 1 part with a hole of diameter 0.5 in inches, centimetres, metres and without units.
for name, code, k in (("units_in", 1, 1 / 25.4), ("units_cm", 5, 0.1), ("units_m", 6, 0.001), ("units_none", 0, 1)):
    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = code
    msp = doc.modelspace()
    size = 50.8 * k
    frame = msp.add_lwpolyline([(0, 0), (size, 0), (size, size / 2), (0, size / 2)], close=True)
    disc = msp.add_circle((size / 4, size / 4), size / 8)
    write(name, doc, [make_path(frame), make_path(disc)], size, size / 2, 1 / k)
