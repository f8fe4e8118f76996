#!/usr/bin/env python3
"""Writes tests/data/hsmm/reach/: three synthetic reach-then-place demonstrations with two task frames.

Provenance: synthetic, made for the teleassist tests (no recorded data). Each demo moves with a
minimum-jerk profile from a start pose to a grasp pose fixed in frame 1 (an object whose position and
yaw differ per demo), then to a place pose fixed in frame 2 (the same for every demo), plus seeded
uniform noise of +-1 mm. Velocities are central differences of the written samples. Run from the
repository root: python3 tests/data/hsmm/generate_reach.py
"""
import math
import os
import random

N = 40
DT = 0.1
OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "reach")
PROVENANCE = "# provenance: synthetic reach demo written by tests/data/hsmm/generate_reach.py (seed 7)"


def qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw)


def axis_angle(axis, deg):
    h = math.radians(deg) / 2
    return (math.cos(h),) + tuple(math.sin(h) * c for c in axis)


def rotate(q, v):
    w, x, y, z = qmul(qmul(q, (0.0,) + tuple(v)), (q[0], -q[1], -q[2], -q[3]))
    return (x, y, z)


def slerp(a, b, s):
    d = sum(x * y for x, y in zip(a, b))
    if d < 0:
        b, d = tuple(-x for x in b), -d
    th = math.acos(min(1.0, d))
    if th < 1e-9:
        return a
    wa, wb = math.sin((1 - s) * th) / math.sin(th), math.sin(s * th) / math.sin(th)
    return tuple(wa * x + wb * y for x, y in zip(a, b))


def minjerk(s):
    return 10 * s**3 - 15 * s**4 + 6 * s**5


def g(v):
    return "%.9g" % v


def main():
    rng = random.Random(7)
    os.makedirs(OUT, exist_ok=True)
    goal_p, goal_q = (0.4, 0.3, 0.3), axis_angle((1, 0, 0), 90)
    frames = []
    for d in range(3):
        obj_p = (0.6 + 0.05 * d, -0.2 + 0.1 * d, 0.1)
        obj_q = axis_angle((0, 0, 1), 40 * d)
        grasp_p = tuple(o + r for o, r in zip(obj_p, rotate(obj_q, (0.0, 0.0, 0.05))))
        grasp_q = qmul(obj_q, axis_angle((0, 1, 0), 30))
        place_p = tuple(o + r for o, r in zip(goal_p, rotate(goal_q, (0.0, 0.05, 0.0))))
        start_p, start_q = (0.3, -0.4 + 0.05 * d, 0.4), (1.0, 0.0, 0.0, 0.0)
        rows = []
        for k in range(N):
            u = k / (N - 1)
            if u <= 0.5:
                s = minjerk(u / 0.5)
                p = tuple(a + s * (b - a) for a, b in zip(start_p, grasp_p))
                q = slerp(start_q, grasp_q, s)
            else:
                s = minjerk((u - 0.5) / 0.5)
                p = tuple(a + s * (b - a) for a, b in zip(grasp_p, place_p))
                q = slerp(grasp_q, goal_q, s)
            p = tuple(c + rng.uniform(-1e-3, 1e-3) for c in p)
            n = math.sqrt(sum(c * c for c in q))
            rows.append([float(g(c)) for c in (DT * (k + 1),) + p + tuple(c / n for c in q)])
        with open(os.path.join(OUT, "demo_%d.csv" % (d + 1)), "w") as f:
            f.write(PROVENANCE + "\n")
            f.write("t,x,y,z,qw,qx,qy,qz,dx,dy,dz,dqw,dqx,dqy,dqz\n")
            for k, r in enumerate(rows):
                a, b = rows[max(k - 1, 0)], rows[min(k + 1, N - 1)]
                v = [(b[c] - a[c]) / (b[0] - a[0]) for c in range(1, 8)]
                f.write(",".join(g(c) for c in r + v) + "\n")
        frames.append([(obj_p, obj_q), (goal_p, goal_q)])
    with open(os.path.join(OUT, "frames.csv"), "w") as f:
        f.write(PROVENANCE.replace("reach demo", "reach frames") + "\n")
        f.write("demo,frame,x,y,z,qw,qx,qy,qz\n")
        for d, fr in enumerate(frames):
            for j, (p, q) in enumerate(fr):
                f.write(",".join([str(d + 1), str(j + 1)] + [g(c) for c in p + q]) + "\n")


if __name__ == "__main__":
    main()
