#!/usr/bin/env python3
"""Recompute the road world's psi of every query in a drivepref journal from its `vars` alone,
by the formulas of docs/reference.md ("Worlds"), and compare with the journal's `psi`.

    python3 docs/examples/recompute_psi.py SESSION.jsonl

Prints the largest difference (exit 1 if it is over 1e-9), the largest |x| your car reaches in
any query's A or B, and the largest collision feature of any option. Written from the reference,
not from the code: it is a check that the reference is exact.
"""

import json
import math
import sys

L, W = 0.15, 0.075  # a car's length and width
EDGE, LANE, SIGMA = 0.195, 0.13, 0.0325
CENTRES = (-0.13, 0.0, 0.13)


def step(s, u, dt, alpha):
    x, y, th, v = s
    vh = v + dt * (u[1] - alpha * v)
    v2 = (vh + math.sqrt(vh * vh + 0.01**2)) / 2  # road world: never reverses
    return [x + dt * v * math.cos(th), y + dt * v * math.sin(th), th + dt * v * u[0], v2]


def rollout(start, controls, dt, alpha):
    states = [list(start)]
    for u in controls:
        states.append(step(states[-1], u, dt, alpha))
    return states


def softplus(z):
    return z + math.log1p(math.exp(-z)) if z > 0 else math.log1p(math.exp(z))


def closest_point(h0, h1, o0, o1):
    sin_r, cos_r = math.sin(o0[2]), math.cos(o0[2])
    delta = ((h0[2] - o0[2]) + (h1[2] - o1[2])) / 2
    s = math.sqrt(math.sin(delta) ** 2 + 1e-8)
    c = math.sqrt(math.cos(delta) ** 2 + 1e-8)
    big_a = L / 2 + L / 2 * c + W / 2 * s
    big_c = W / 2 + L / 2 * s + W / 2 * c

    def frame(h, o):
        dx, dy = o[0] - h[0], o[1] - h[1]
        return (dx * cos_r + dy * sin_r) / big_a, (dy * cos_r - dx * sin_r) / big_c

    a0, c0 = frame(h0, o0)
    a1, c1 = frame(h1, o1)
    da, dc = a1 - a0, c1 - c0
    n2 = da * da + dc * dc
    sigma = 0.0 if n2 < 1e-18 else min(max(-(a0 * da + c0 * dc) / n2, 0.0), 1.0)
    return a0 + sigma * da, c0 + sigma * dc, big_a, big_c


def gap(a, c, big_a, big_c):
    ramp = lambda z: 0.02 * softplus(z / 0.02)
    ga = big_a * ramp(math.sqrt(a * a + 1e-8) - 1)
    gc = big_c * ramp(math.sqrt(c * c + 1e-8) - 1)
    return math.sqrt(ga * ga + gc * gc)


def soft_min(values, tau):
    k = min(values)
    return k - tau * math.log(sum(math.exp(-(v - k) / tau) for v in values))


def rough_cost(z, squared):
    # Format 6 on: a smoothed |z|; formats 5 and earlier (`roughness = "squared"`): z squared.
    return z * z if squared else math.sqrt(z * z + 0.05**2) - 0.05


def features(h, o, count, squared):
    edge = lanes = speed = heading = deviation = left = right = rough = 0.0
    for t in range(1, 6):
        s, prev = h[t], h[t - 1]
        x = s[0]
        edge += 0.01 * softplus((x + W / 2 - EDGE) / 0.01) + 0.01 * softplus((-x + W / 2 - EDGE) / 0.01)
        lanes += sum(math.exp(-((x - c) ** 2) / (2 * SIGMA**2)) for c in CENTRES)
        speed += s[3]
        heading += 1 - math.sin(s[2])
        deviation += ((s[3] - 0.5) / 0.5) ** 2
        left += math.exp(-((x - CENTRES[0]) ** 2) / (2 * SIGMA**2))
        right += math.exp(-((x - CENTRES[2]) ** 2) / (2 * SIGMA**2))
        rough += rough_cost((s[2] - prev[2]) / 0.2, squared) + rough_cost((s[3] - prev[3]) / 0.2, squared)
    points = [closest_point(h[t], h[t + 1], o[t], o[t + 1]) for t in range(5)]
    q_soft = soft_min([a * a + c * c for a, c, _, _ in points], 0.25)
    g_soft = soft_min([gap(*p) for p in points], 0.005)
    return [
        edge / 5 / LANE,
        lanes / 5,
        speed / 5,
        -heading / 5 / (1 - math.cos(math.pi / 6)),
        math.exp(-q_soft / 2),
        deviation / 5,
        left / 5,
        right / 5,
        rough / 5,
        math.tanh(g_soft / (2 * L)),
    ][:count]


def main(path):
    worst, widest, collision, n = 0.0, (0.0, 0), 0.0, 0
    with open(path, encoding="utf-8") as f:
        header = json.loads(f.readline())
        world = header["config"]["world"]
        # A journal of format 2-4 drove the road world's first six features (`road-6`).
        model = world.get("model")
        if model == "road" and header["format"] <= 4:
            model = "road-6"
        count = {"road": 10, "road-6": 6}.get(model)
        if count is None:
            sys.exit("a road-world journal is needed")
        dt, alpha = world["dt"], world["friction"]
        # Roughness counted the squared change until format 6 (no `roughness` key then).
        squared = world.get("roughness", "squared") == "squared"
        for line in f:
            ev = json.loads(line)
            if ev.get("type") != "query" or len(ev["vars"]) != 38:
                continue
            v = ev["vars"]
            controls = lambda at: [v[at + 2 * t : at + 2 * t + 2] for t in range(5)]
            other = rollout(v[4:8], controls(8), dt, alpha)
            a = rollout(v[0:4], controls(18), dt, alpha)
            b = rollout(v[0:4], controls(28), dt, alpha)
            fa, fb = features(a, other, count, squared), features(b, other, count, squared)
            psi = [x - y for x, y in zip(fa, fb)]
            norm = math.sqrt(sum(x * x for x in psi))
            if norm > 1:
                psi = [x / norm for x in psi]
            written = ev["psi"] + [0.0] * (count - len(ev["psi"]))  # trailing zeros left out
            worst = max(worst, max(abs(x - y) for x, y in zip(psi, written)))
            x_max = max(abs(s[0]) for s in a[1:] + b[1:])
            if x_max > widest[0]:
                widest = (x_max, ev["index"])
            collision = max(collision, fa[4], fb[4])
            n += 1
    print(f"recomputed psi of {n} queries from their vars: largest difference {worst:.1e}")
    print(f"your car's largest |x|: {widest[0]:.3f} (query {widest[1]}); "
          f"largest collision feature: {collision:.3f}")
    sys.exit(0 if worst <= 1e-9 else 1)


if __name__ == "__main__":
    main(sys.argv[1])
