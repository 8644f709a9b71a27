#!/usr/bin/env python3
"""Speed against accuracy as an SVG: block RMS error (%) against CPU
seconds (log scale), one panel per scene, one line per renderer.

  ladderplot.py LADDER.tsv OUT.svg

LADDER.tsv: lines 'scene renderer cpu_seconds error_percent' (tab or
space separated, '#' comments). Written by hand-free code only: plain SVG
text, no plotting library, so any machine with python3 makes it."""
import math, sys
from collections import defaultdict

rows = defaultdict(lambda: defaultdict(list))
for line in open(sys.argv[1]):
    if not line.strip() or line.startswith("#"):
        continue
    scene, rend, cpu, err = line.split()[:4]
    rows[scene][rend].append((float(cpu), float(err)))

W, H, M = 360, 300, 52          # panel size and margin
colours = {"radpict": "#c0392b", "rpict": "#2c6fbb"}
scenes = list(rows)
allc = [c for s in rows.values() for r in s.values() for c, _ in r]
alle = [e for s in rows.values() for r in s.values() for _, e in r]
x0, x1 = math.floor(math.log10(min(allc))), math.ceil(math.log10(max(allc)))
e1 = math.ceil(max(alle + [2.0]) + 0.5)
out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W * len(scenes) + M}" height="{H + M}" '
       f'font-family="sans-serif" font-size="12">',
       f'<rect width="100%" height="100%" fill="white"/>']
for k, scene in enumerate(scenes):
    ox = M + k * W
    pw, ph = W - 40, H - 40
    sx = lambda c: ox + pw * (math.log10(c) - x0) / (x1 - x0)
    sy = lambda e: 20 + ph * (1 - e / e1)
    out.append(f'<text x="{ox + pw / 2}" y="14" text-anchor="middle" font-weight="bold">{scene}</text>')
    out.append(f'<rect x="{ox}" y="20" width="{pw}" height="{ph}" fill="none" stroke="#444"/>')
    for d in range(x0, x1 + 1):          # decades of CPU seconds
        for m in (1, 2, 5):
            c = m * 10 ** d
            if c > 10 ** x1:
                break
            x = sx(c)
            out.append(f'<line x1="{x:.1f}" y1="20" x2="{x:.1f}" y2="{20 + ph}" stroke="#ddd"/>')
            out.append(f'<text x="{x:.1f}" y="{36 + ph}" text-anchor="middle">{c:g}</text>')
    for e in range(0, e1 + 1):           # error every percent
        y = sy(e)
        out.append(f'<line x1="{ox}" y1="{y:.1f}" x2="{ox + pw}" y2="{y:.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{ox - 6}" y="{y + 4:.1f}" text-anchor="end">{e}</text>')
    y2 = sy(2.0)                          # the 2 % goal
    out.append(f'<line x1="{ox}" y1="{y2:.1f}" x2="{ox + pw}" y2="{y2:.1f}" stroke="#888" stroke-dasharray="5,4"/>')
    out.append(f'<text x="{ox + pw - 4}" y="{y2 - 4:.1f}" text-anchor="end" fill="#666">2 % goal</text>')
    for j, (rend, pts) in enumerate(sorted(rows[scene].items())):
        pts.sort()
        col = colours.get(rend, "#333")
        path = " ".join(f"{sx(c):.1f},{sy(e):.1f}" for c, e in pts)
        out.append(f'<polyline points="{path}" fill="none" stroke="{col}" stroke-width="2"/>')
        for c, e in pts:
            out.append(f'<circle cx="{sx(c):.1f}" cy="{sy(e):.1f}" r="3.5" fill="{col}"/>')
        out.append(f'<text x="{ox + 10}" y="{40 + 16 * j}" fill="{col}" font-weight="bold">{rend}</text>')
    out.append(f'<text x="{ox + pw / 2}" y="{52 + ph}" text-anchor="middle">CPU seconds (log)</text>')
out.append(f'<text transform="translate(14,{20 + (H - 40) / 2}) rotate(-90)" text-anchor="middle">'
           f'block RMS error against rpict reference, %</text>')
out.append("</svg>")
open(sys.argv[2], "w").write("\n".join(out) + "\n")
