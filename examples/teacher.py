#!/usr/bin/env python3
"""An external teacher for drivepref: a "commuter" who judges the picture, not any weights.

Run it through drivepref:

    drivepref oracle --teacher "exec:python3 examples/teacher.py" --queries 20 --likert

It speaks protocol 1 (docs/reference.md, "Exec protocol"): one JSON object per line on stdin; one reply
line on stdout for each `query` ({"answer": "A" | "B" | "equal" | "skip"}) and each `likert`
item ({"rating": 1..7}); nothing for `hello` and `end`. Anything printed to stderr reaches the
user's terminal.

The commuter never touches the other car or leaves the road; after that, it likes the right-hand
lane (x = +0.13), a speed near 0.6 and a heading along the road.
"""

import json
import math
import sys

world = {}


def corners(s, length, width):
    c, n = math.cos(s["heading"]), math.sin(s["heading"])
    hl, hw = length / 2, width / 2
    return [
        (s["x"] + l * c - w * n, s["y"] + l * n + w * c)
        for l, w in ((hl, hw), (hl, -hw), (-hl, -hw), (-hl, hw))
    ]


def overlap(a, b, length, width):
    """Separating-axis test of two car footprints."""
    ca, cb = corners(a, length, width), corners(b, length, width)
    for s in (a, b):
        c, n = math.cos(s["heading"]), math.sin(s["heading"])
        for ax in ((c, n), (-n, c)):
            pa = [p[0] * ax[0] + p[1] * ax[1] for p in ca]
            pb = [p[0] * ax[0] + p[1] * ax[1] for p in cb]
            if max(pa) < min(pb) or max(pb) < min(pa):
                return False
    return True


def between(a, b, f):
    return {k: a[k] + f * (b[k] - a[k]) for k in ("x", "y", "heading", "speed")}


def judge(drive):
    """(hard rules broken, score in [0, 1]) of one drive."""
    car = world["car"]
    lo, hi = world["road_edges"]
    human, other = drive["human"], drive["other"]
    broken = 0
    for t in range(len(human) - 1):
        for k in range(8):
            h = between(human[t], human[t + 1], k / 8)
            o = between(other[t], other[t + 1], k / 8)
            if overlap(h, o, car["length"], car["width"]):
                broken += 1
            if not lo <= h["x"] <= hi:
                broken += 1
    right = world["lane_centres"][-1]
    lane = sum(1 - min(abs(s["x"] - right) / world["lane_width"], 1) for s in human) / len(human)
    speed = sum(s["speed"] for s in human) / len(human)
    pace = 1 - min(((speed - 0.6) / 0.4) ** 2, 1)
    heading = sum(abs(s["heading"] - math.pi / 2) for s in human) / len(human)
    straight = 1 - min(heading / (math.pi / 6), 1)
    return broken, 0.5 * lane + 0.3 * pace + 0.2 * straight


def reply(obj):
    sys.stdout.write(json.dumps(obj) + "\n")
    sys.stdout.flush()


for line in sys.stdin:
    msg = json.loads(line)
    kind = msg.get("type")
    if kind == "hello":
        if msg.get("protocol") != 1:
            sys.exit("teacher.py speaks protocol 1 only")
        world = msg["world"]
    elif kind == "query":
        (ba, sa), (bb, sb) = judge(msg["a"]), judge(msg["b"])
        if ba != bb:
            answer = "A" if ba < bb else "B"
        elif abs(sa - sb) < 1e-6:
            answer = "equal"
        else:
            answer = "A" if sa > sb else "B"
        reply({"answer": answer})
    elif kind == "likert":
        broken, score = judge(msg["drive"])
        reply({"rating": 1 if broken else max(1, min(7, round(1 + 6 * score)))})
    elif kind == "end":
        break
