#!/usr/bin/env python3
"""Draws the flight-technical-error figures of docs/tgf-validation.md from a run's tracks.csv.

    volant run traffic/vv18-piloted-fte-250kt --out out/vv18
    python3 tools/fte_figures.py out/vv18/tracks.csv --sigma-nm 0.7 --prefix docs/tgf-validation/vv18

writes <prefix>_offset.svg (the first aircraft's true cross track and the FTE offset it
steers to, nm, against time) and <prefix>_histogram.svg (the cross track of every aircraft
on the circuit's long legs, as the test `flight_technical_error_v_v_18_to_21` samples it,
against the normal density of the model's sigma). Only the standard library is used.
"""

import argparse
import csv
import math

NM = 1852.0
W, H, L, R, T, B = 720, 360, 70, 20, 30, 50


def frame(title, xlabel, ylabel, x0, x1, y0, y1, xticks, yticks):
    sx = lambda x: L + (x - x0) / (x1 - x0) * (W - L - R)
    sy = lambda y: H - B - (y - y0) / (y1 - y0) * (H - T - B)
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
        f'<rect width="{W}" height="{H}" fill="white"/>',
        f'<text x="{W / 2}" y="18" text-anchor="middle" font-size="14">{title}</text>',
        f'<rect x="{L}" y="{T}" width="{W - L - R}" height="{H - T - B}" fill="none" stroke="black"/>',
        f'<text x="{W / 2}" y="{H - 12}" text-anchor="middle">{xlabel}</text>',
        f'<text x="16" y="{H / 2}" text-anchor="middle" transform="rotate(-90 16 {H / 2})">{ylabel}</text>',
    ]
    for x in xticks:
        out.append(f'<line x1="{sx(x)}" y1="{H - B}" x2="{sx(x)}" y2="{H - B + 5}" stroke="black"/>')
        out.append(f'<text x="{sx(x)}" y="{H - B + 18}" text-anchor="middle">{x:g}</text>')
    for y in yticks:
        out.append(f'<line x1="{L - 5}" y1="{sy(y)}" x2="{L}" y2="{sy(y)}" stroke="black"/>')
        out.append(f'<line x1="{L}" y1="{sy(y)}" x2="{W - R}" y2="{sy(y)}" stroke="#ddd"/>')
        out.append(f'<text x="{L - 8}" y="{sy(y) + 4}" text-anchor="end">{y:g}</text>')
    return out, sx, sy


def polyline(points, sx, sy, colour):
    pts = " ".join(f"{sx(x):.1f},{sy(y):.1f}" for x, y in points)
    return f'<polyline points="{pts}" fill="none" stroke="{colour}" stroke-width="1.2"/>'


def ticks(lo, hi, n=6):
    step = (hi - lo) / n
    mag = 10 ** math.floor(math.log10(step))
    step = min((m * mag for m in (1, 2, 5, 10) if m * mag >= step))
    t = math.ceil(lo / step) * step
    out = []
    while t <= hi + 1e-9:
        out.append(round(t, 10))
        t += step
    return out


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("tracks", help="tracks.csv of a circuit case")
    p.add_argument("--sigma-nm", type=float, required=True, help="the FTE model's sigma, nm")
    p.add_argument("--prefix", required=True, help="output path prefix")
    a = p.parse_args()
    rows = list(csv.DictReader(open(a.tracks)))
    first = rows[0]["id"]
    series = [
        (float(r["time_s"]) / 60.0, float(r["cross_track_m"]) / NM, float(r["fte_m"]) / NM)
        for r in rows
        if r["id"] == first and r["guidance"] == "route"
    ]
    samples = [
        float(r["cross_track_m"]) / NM
        for r in rows
        if r["guidance"] == "route"
        and int(r["segment"]) % 2 == 0
        and 15.0 < float(r["distance_to_go_m"]) / NM < 85.0
        and float(r["time_s"]) >= 600.0
    ]
    rms = math.sqrt(sum(x * x for x in samples) / len(samples))

    lim = 3.5 * a.sigma_nm
    t1 = series[-1][0]
    out, sx, sy = frame(
        f"{first}: true cross track (blue) and the FTE offset flown (red)",
        "time, min", "nm, positive right of the route", 0, t1, -lim, lim, ticks(0, t1), ticks(-lim, lim),
    )
    out.append(polyline([(t, f) for t, _, f in series], sx, sy, "#c33"))
    out.append(polyline([(t, x) for t, x, _ in series], sx, sy, "#14c"))
    out.append("</svg>")
    open(f"{a.prefix}_offset.svg", "w").write("\n".join(out) + "\n")

    bins = 28
    width = 2 * lim / bins
    counts = [0] * bins
    for x in samples:
        k = int((x + lim) // width)
        if 0 <= k < bins:
            counts[k] += 1
    dens = [c / (len(samples) * width) for c in counts]
    peak = 1.0 / (a.sigma_nm * math.sqrt(2 * math.pi))
    top = 1.15 * max(max(dens), peak)
    out, sx, sy = frame(
        f"cross track on the long legs, {len(samples)} rows, rms {rms:.3f} nm; normal density, sigma {a.sigma_nm} nm",
        "cross track, nm", "density, 1/nm", -lim, lim, 0, top, ticks(-lim, lim), ticks(0, top, 5),
    )
    for k, d in enumerate(dens):
        x0 = -lim + k * width
        out.append(
            f'<rect x="{sx(x0):.1f}" y="{sy(d):.1f}" width="{sx(x0 + width) - sx(x0):.1f}" '
            f'height="{sy(0) - sy(d):.1f}" fill="#9bd" stroke="#579"/>'
        )
    curve = [
        (x, math.exp(-0.5 * (x / a.sigma_nm) ** 2) * peak)
        for x in (-lim + i * 2 * lim / 200 for i in range(201))
    ]
    out.append(polyline(curve, sx, sy, "#c33"))
    out.append("</svg>")
    open(f"{a.prefix}_histogram.svg", "w").write("\n".join(out) + "\n")
    print(f"{a.tracks}: {len(samples)} samples, rms {rms:.3f} nm")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
