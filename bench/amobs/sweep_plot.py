#!/usr/bin/env python3
"""Plots amobs_sweep's output (stdin) as AMOBS time against |r|, log-log, one line per input and sign: SVG on stdout."""
import math
import re
import sys

series, name = {}, None
for line in sys.stdin:
    head = re.match(r"^(\S.*?): \d+ points", line)
    if head:
        name = head.group(1)
        continue
    row = re.match(r"^\s+(-?[\d.]+)\s+([\d.]+)\s+\d+", line)
    if row and name:
        r, t = float(row.group(1)), float(row.group(2))
        series.setdefault(f"{name} ({'r &lt; 0' if r < 0 else 'r &gt; 0'})", []).append((abs(r), t))

W, H, L, B = 900, 420, 60, 40
rs = [p[0] for s in series.values() for p in s]
ts = [p[1] for s in series.values() for p in s]
x0, x1 = math.log10(min(rs)), math.log10(max(rs))
y0, y1 = math.log10(min(ts)) - 0.1, math.log10(max(ts)) + 0.1
X = lambda r: L + (math.log10(r) - x0) / (x1 - x0) * (W - L - 330)
Y = lambda t: H - B - (math.log10(t) - y0) / (y1 - y0) * (H - B - 20)
colours = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22",
           "#17becf", "#393b79", "#637939"]
out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="11">',
       f'<rect width="{W}" height="{H}" fill="white"/>',
       f'<line x1="{L}" y1="{H - B}" x2="{W - 330}" y2="{H - B}" stroke="black"/>',
       f'<line x1="{L}" y1="20" x2="{L}" y2="{H - B}" stroke="black"/>',
       f'<text x="{(L + W - 330) / 2}" y="{H - 8}" text-anchor="middle">|r| (mm, log)</text>',
       f'<text x="14" y="{H / 2}" transform="rotate(-90 14 {H / 2})" text-anchor="middle">AMOBS CPU ms (log)</text>']
for e in range(math.floor(x0), math.ceil(x1) + 1):
    for m in (1, 3):
        v = m * 10 ** e
        if min(rs) <= v <= max(rs):
            out.append(f'<text x="{X(v):.1f}" y="{H - B + 14}" text-anchor="middle">{v:g}</text>')
for e in range(math.floor(y0), math.ceil(y1) + 1):
    for m in (1, 3):
        v = m * 10 ** e
        if 10 ** y0 <= v <= 10 ** y1:
            out.append(f'<text x="{L - 6}" y="{Y(v) + 4:.1f}" text-anchor="end">{v:g}</text>')
            out.append(f'<line x1="{L}" y1="{Y(v):.1f}" x2="{W - 330}" y2="{Y(v):.1f}" stroke="#ddd"/>')
inputs = []  # one colour per input; its r > 0 line is dashed
for i, (label, pts) in enumerate(series.items()):
    name = label.rsplit(" (", 1)[0]
    if name not in inputs:
        inputs.append(name)
    c = colours[inputs.index(name) % len(colours)]
    dash = ' stroke-dasharray="5 3"' if "&gt;" in label else ""
    pts.sort()
    path = " ".join(f"{X(r):.1f},{Y(t):.1f}" for r, t in pts)
    out.append(f'<polyline points="{path}" fill="none" stroke="{c}" stroke-width="1.5"{dash}/>')
    out.append(f'<text x="{W - 320}" y="{30 + 14 * i}" fill="{c}">{label}</text>')
out.append("</svg>")
print("\n".join(out))
