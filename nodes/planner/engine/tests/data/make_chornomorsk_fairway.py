#!/usr/bin/env python3
"""Writes the constructed Chornomorsk approach areas (GeoJSON, RFC 7946).

NOT A CHART. The channel is made by this project around the waypoints of
seed 001 Table 3 (tests/data/chornomorsk_table3.csv): each side of the
channel is the line parallel to a leg at a fixed offset, consecutive lines
meet at the corners (mitred), and the channel runs on 300 m before WP 0 and
60 m past WP 3 (the berth). The offsets are in metres on a local plane at
WP 1 (WGS 84 radii of curvature; over 2.5 km that plane is true to
millimetres). The "pier" is a no-go rectangle on the port side of the last
leg, biting into the channel. Real depths, the real channel and the real
piers of Chornomorsk are on the charts, not here.

    python3 make_chornomorsk_fairway.py     # writes the two .geojson files beside it

chornomorsk_fairway.geojson: a 200 m channel (100 m either side of every leg)
and the pier, from 40 m to 140 m to port of the last leg, from 80 m past WP 2
to 40 m past WP 3.
chornomorsk_fairway_narrow.geojson: the same with the port side of the leg
WP 1 -> WP 2 moved in to 10 m from the track.
"""
import json
import math
import os
import re

A = 6378137.0
F = 1 / 298.257223563
E2 = F * (2 - F)

# Seed 001 Table 3, as printed (degrees, minutes).
WPS = [(46, 18.93, 30, 41.58), (46, 19.30, 30, 39.95), (46, 19.71, 30, 39.80), (46, 19.83, 30, 39.86)]
WPS = [(d + m / 60.0, e + n / 60.0) for d, m, e, n in WPS]  # (lat, lon) degrees

LAT0, LON0 = WPS[1]
PHI0 = math.radians(LAT0)
M = A * (1 - E2) / (1 - E2 * math.sin(PHI0) ** 2) ** 1.5
N = A / math.sqrt(1 - E2 * math.sin(PHI0) ** 2)


def to_plane(lat, lon):
    """(north, east) metres from WP 1."""
    return (math.radians(lat - LAT0) * M, math.radians(lon - LON0) * N * math.cos(PHI0))


def to_geo(north, east):
    """[lon, lat] degrees, rounded to 1e-7 degree (about 1 cm)."""
    lat = LAT0 + math.degrees(north / M)
    lon = LON0 + math.degrees(east / (N * math.cos(PHI0)))
    return [round(lon, 7), round(lat, 7)]


P = [to_plane(*w) for w in WPS]


def unit(a, b):
    d = (b[0] - a[0], b[1] - a[1])
    n = math.hypot(*d)
    return (d[0] / n, d[1] / n)


def port_normal(u):
    # x north, y east: starboard of heading (un, ue) is (-ue, un); port the opposite.
    return (u[1], -u[0])


def offset_line(a, b, side, w):
    """The line parallel to a->b, w metres to port (side=+1) or starboard (-1)."""
    u = unit(a, b)
    n = port_normal(u)
    return ((a[0] + side * w * n[0], a[1] + side * w * n[1]), u)


def meet(l1, l2):
    (p, u), (q, v) = l1, l2
    den = u[0] * v[1] - u[1] * v[0]
    t = ((q[0] - p[0]) * v[1] - (q[1] - p[1]) * v[0]) / den
    return (p[0] + t * u[0], p[1] + t * u[1])


def along(p, u, s):
    return (p[0] + s * u[0], p[1] + s * u[1])


def channel(port_w, stbd_w, before_m=300.0, after_m=60.0):
    """Exterior ring (counter-clockwise on the chart) of the channel with
    per-leg offsets to port and starboard."""
    legs = list(zip(P[:-1], P[1:]))
    u_first = unit(*legs[0])
    u_last = unit(*legs[-1])
    start = along(P[0], u_first, -before_m)
    end = along(P[-1], u_last, after_m)
    sides = {}
    for side, widths in ((+1, port_w), (-1, stbd_w)):
        lines = [offset_line(a, b, side, w) for (a, b), w in zip(legs, widths)]
        n0 = port_normal(u_first)
        nl = port_normal(u_last)
        pts = [(start[0] + side * widths[0] * n0[0], start[1] + side * widths[0] * n0[1])]
        pts += [meet(lines[i], lines[i + 1]) for i in range(len(lines) - 1)]
        pts.append((end[0] + side * widths[-1] * nl[0], end[1] + side * widths[-1] * nl[1]))
        sides[side] = pts
    # Starboard side forward, port side back: counter-clockwise seen from
    # above on a chart (east right, north up) for a channel sailed forward.
    ring = sides[-1] + sides[+1][::-1]
    ring.append(ring[0])
    return [to_geo(*p) for p in ring]


def pier():
    u = unit(P[2], P[3])
    n = port_normal(u)
    s0, s1 = 80.0, math.hypot(P[3][0] - P[2][0], P[3][1] - P[2][1]) + 40.0
    corners = []
    for s, w in ((s0, 40.0), (s1, 40.0), (s1, 140.0), (s0, 140.0)):
        base = along(P[2], u, s)
        corners.append((base[0] + w * n[0], base[1] + w * n[1]))
    ring = corners + [corners[0]]
    # Counter-clockwise on the chart: reverse if the shoelace says clockwise
    # (x north, y east: the chart's (east, north) swaps the sign).
    area = sum(a[1] * b[0] - b[1] * a[0] for a, b in zip(ring[:-1], ring[1:]))
    if area < 0:
        ring = ring[::-1]
    return [to_geo(*p) for p in ring]


def collection(port_w, stbd_w, title):
    return {
        "type": "FeatureCollection",
        "name": title,
        "features": [
            {
                "type": "Feature",
                "properties": {
                    "usv:area": "fairway",
                    "name": "Chornomorsk approach channel (constructed, not a chart)",
                },
                "geometry": {"type": "Polygon", "coordinates": [channel(port_w, stbd_w)]},
            },
            {
                "type": "Feature",
                "properties": {"usv:area": "no_go", "name": "Fishing Port pier (constructed, not a chart)"},
                "geometry": {"type": "Polygon", "coordinates": [pier()]},
            },
        ],
    }


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    for name, port_w, title in (
        ("chornomorsk_fairway.geojson", [100.0, 100.0, 100.0], "Chornomorsk approach, 200 m channel"),
        ("chornomorsk_fairway_narrow.geojson", [100.0, 10.0, 100.0], "Chornomorsk approach, port side of leg 1-2 at 10 m"),
    ):
        doc = collection(port_w, [100.0, 100.0, 100.0], title)
        text = json.dumps(doc, indent=1)
        # One position a line: [lon, lat].
        text = re.sub(r"\[\s*(-?[0-9.]+),\s*(-?[0-9.]+)\s*\]", r"[\1, \2]", text)
        with open(os.path.join(here, name), "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
