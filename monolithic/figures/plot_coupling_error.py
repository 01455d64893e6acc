"""Plot the coupling-error table written by `examples/coupling_error.rs --markdown <md>` as an
SVG (log-log: |STD error| of wreck heave and pitch against the communication step, one line
per algorithm). Plain SVG, no plotting library.

Usage: python3 plot_coupling_error.py <table.md> <out.svg>
"""
import math
import sys


def read(md):
    rows = {}
    with open(md, encoding="utf-8") as f:
        for line in f:
            c = [x.strip() for x in line.strip().strip("|").split("|")]
            if len(c) < 6 or not c[1].replace(".", "", 1).isdigit():
                continue
            try:
                h = float(c[1])
                eh = abs(float(c[3].replace("%", "")))
                ep = abs(float(c[5].replace("%", "")))
            except ValueError:
                continue
            rows.setdefault(c[0], []).append((h, eh, ep))
    return rows


def panel(x0, y0, w, h, rows, k, title):
    hs = [r[0] for v in rows.values() for r in v]
    es = [max(r[k], 1e-3) for v in rows.values() for r in v]
    lx0, lx1 = math.log10(min(hs)) - 0.1, math.log10(max(hs)) + 0.1
    ly0, ly1 = math.floor(math.log10(min(es))), math.ceil(math.log10(max(es)))
    X = lambda v: x0 + (math.log10(v) - lx0) / (lx1 - lx0) * w
    Y = lambda v: y0 + h - (math.log10(max(v, 1e-3)) - ly0) / (ly1 - ly0) * h
    out = [f'<rect x="{x0}" y="{y0}" width="{w}" height="{h}" fill="none" stroke="#444"/>',
           f'<text x="{x0 + w / 2}" y="{y0 - 8}" text-anchor="middle" font-size="13">{title}</text>']
    for e in range(ly0, ly1 + 1):
        y = Y(10.0 ** e)
        out.append(f'<line x1="{x0}" y1="{y:.1f}" x2="{x0 + w}" y2="{y:.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{x0 - 5}" y="{y + 4:.1f}" text-anchor="end" font-size="11">{10.0 ** e:g} %</text>')
    for v in sorted(set(hs)):
        x = X(v)
        out.append(f'<line x1="{x:.1f}" y1="{y0}" x2="{x:.1f}" y2="{y0 + h}" stroke="#eee"/>')
        out.append(f'<text x="{x:.1f}" y="{y0 + h + 15}" text-anchor="middle" font-size="11">{v:g}</text>')
    out.append(f'<text x="{x0 + w / 2}" y="{y0 + h + 32}" text-anchor="middle" font-size="12">communication step H [s]</text>')
    colors = ["#d62728", "#1f77b4", "#2ca02c", "#9467bd"]
    for i, (name, v) in enumerate(sorted(rows.items())):
        v = sorted(v)
        pts = " ".join(f"{X(r[0]):.1f},{Y(r[k]):.1f}" for r in v)
        out.append(f'<polyline points="{pts}" fill="none" stroke="{colors[i % 4]}" stroke-width="2"/>')
        for r in v:
            out.append(f'<circle cx="{X(r[0]):.1f}" cy="{Y(r[k]):.1f}" r="3" fill="{colors[i % 4]}"/>')
        out.append(f'<text x="{x0 + 8}" y="{y0 + 16 + 15 * i}" font-size="11" fill="{colors[i % 4]}">{name}</text>')
    return out


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    rows = read(sys.argv[1])
    if not rows:
        print(f"{sys.argv[1]}: no table rows")
        return 1
    parts = ['<svg xmlns="http://www.w3.org/2000/svg" width="820" height="330" font-family="sans-serif">',
             '<rect width="100%" height="100%" fill="white"/>']
    parts += panel(70, 30, 320, 240, rows, 1, "|STD error| of wreck heave vs monolithic")
    parts += panel(480, 30, 320, 240, rows, 2, "|STD error| of wreck pitch vs monolithic")
    parts.append("</svg>")
    with open(sys.argv[2], "w", encoding="utf-8") as f:
        f.write("\n".join(parts) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
