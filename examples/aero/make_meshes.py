#!/usr/bin/env python3
"""Writes the closed meshes of the bundled aero databases (examples/aero/README.md).

Every mesh is centred on its symmetry centre, in body axes (x forward, y right, z down),
metres, counter-clockwise seen from outside, and triangulated mirror-symmetrically
(each quad split into four triangles about its centre, caps as fans about their
centre), so the tables are exact mirror images across the body's symmetry planes
(docs/physics.md 10.1: a diagonal split breaks that).
"""
import math
import sys


class Mesh:
    def __init__(self, name):
        self.name, self.v, self.f = name, [], []

    def vertex(self, p):
        self.v.append(p)
        return len(self.v)  # OBJ ids are 1-based

    def quad(self, a, b, c, d):
        pts = [self.v[i - 1] for i in (a, b, c, d)]
        o = self.vertex(tuple(sum(p[k] for p in pts) / 4.0 for k in range(3)))
        self.f += [(a, b, o), (b, c, o), (c, d, o), (d, a, o)]

    def write(self, path, comment):
        with open(path, "w") as out:
            out.write("# %s\n# written by examples/aero/make_meshes.py\no %s\n" % (comment, self.name))
            for p in self.v:
                out.write("v %s %s %s\n" % tuple(repr(x + 0.0) for x in p))
            for t in self.f:
                out.write("f %d %d %d\n" % t)


def box(name, lx, ly, lz):
    m = Mesh(name)
    v = [m.vertex(((0.5 if k & 1 else -0.5) * lx, (0.5 if k & 2 else -0.5) * ly, (0.5 if k & 4 else -0.5) * lz))
         for k in range(8)]
    for q in ((0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)):
        m.quad(*(v[i] for i in q))
    return m


def cylinder(name, r, l, n):
    assert n % 4 == 0
    m = Mesh(name)
    exact = {0: (1.0, 0.0), 1: (0.0, 1.0), 2: (-1.0, 0.0), 3: (0.0, -1.0)}
    back, front = [], []
    for k in range(n):
        c, s = exact[4 * k // n] if (4 * k) % n == 0 else (math.cos(2 * math.pi * k / n), math.sin(2 * math.pi * k / n))
        back.append(m.vertex((-0.5 * l, r * c, r * s)))
        front.append(m.vertex((0.5 * l, r * c, r * s)))
    cf, cb = m.vertex((0.5 * l, 0.0, 0.0)), m.vertex((-0.5 * l, 0.0, 0.0))
    for k in range(n):
        k1 = (k + 1) % n
        m.quad(back[k], back[k1], front[k1], front[k])
        m.f += [(cf, front[k], front[k1]), (cb, back[k1], back[k])]
    return m


def main(folder):
    box("cube", 0.1, 0.1, 0.1).write(folder + "/cube.obj", "cube, 10 cm edge")
    box("box", 0.3, 0.2, 0.03).write(folder + "/box.obj", "plate-like box, 30 x 20 x 3 cm (x, y, z)")
    box("plate", 0.3, 0.3, 0.003).write(folder + "/plate.obj", "flat square plate, 30 x 30 cm, 3 mm thick, normal z")
    cylinder("cylinder", 0.05, 0.3, 64).write(folder + "/cylinder.obj",
                                              "circular cylinder, diameter 10 cm, length 30 cm, axis x, 64 facets")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
