#!/usr/bin/python3
"""Generates the synthetic launch pad of examples/pad: facility meshes, a
plume-plus-ground-wind flow field as a two-block Plot3D solution, and the
aero database of a foam plate. Everything here is synthetic and only meant
to look like a pad: shapes and flow are made up, not measured.

    /usr/bin/python3 examples/pad/make_pad.py [OUTDIR]     (default: the script's folder)

Frames and units as in dtraj (docs/conventions.md): SI, world z up, the vehicle
on the z axis, the tower on its -y side, the ground wind towards +x.

Scene
  deck.obj     mobile-launcher deck, 100 x 100 m at z = 10 m, with a 12 x 12 m
               flame-trench opening under the vehicle, its side walls down to the
               ground, and the trench walls under the opening
  tower.obj    umbilical tower, 8 x 8 m, from the deck to z = 90 m, its face at y = -16 m
  vehicle.obj  the vehicle: a cylinder of radius 3.7 m from z = 14 m to 75 m with a cone to 85 m

Flow (one analytic field sampled at the nodes of both blocks, so the blocks agree
where they overlap; the finer block serves there)
  ground wind  u = 9 m/s (z_s / 10 m)^(1/7) towards +x, z_s the height above the
               surface (deck or ground), US76 sea-level air
  plume        a hot jet down the vehicle axis from the nozzle (z = 14 m) into the
               trench: speed 260 m/s, Gaussian radius 2.2 m growing 0.12 m per m,
               1400 K above ambient at the core
  trench jet   the exhaust leaving the trench along the ground towards +x:
               80 m/s decaying as 1/(1 + x/35 m), 6 m wide, 5 m deep
  entrainment  air drawn towards the plume above the deck, 4 m/s at the plume
  Pressure is ambient everywhere (a free jet); density follows from p = rho R T.
Block 1 covers the pad coarsely (x -120..220 m, y -120..120 m, z 0..130 m, stretched
towards the ground and the axis); block 2 resolves the plume and the trench jet
(x -14..80 m, y -14..14 m, z 0..22 m). Both are written as Fortran unformatted,
little-endian float32 files, Q nondimensional with a-infinity scaling
(docs/field_formats.md 1.5) against p = 101325 Pa, T = 288.15 K.

Foam plate aero (foam_plate.aero): a 30 x 20 x 3 cm plate, per-axis cross-flow drag
(each body axis carries -q S_i Cd u_i |u_i| / V^2 with its face area S_i, Cd = 1.17, the
flat plate broadside value), so that a tilted plate gets lift as well as drag, with
roll, pitch and yaw damping of -0.5 per rad. Reference area: the large face.
"""
import math
import os
import struct
import sys

import numpy as np

GAMMA, R_GAS = 1.4, 287.05
P_INF, T_INF = 101325.0, 288.15
A_INF = math.sqrt(GAMMA * R_GAS * T_INF)
RHO_INF = P_INF / (R_GAS * T_INF)

DECK_Z, DECK_HALF, HOLE_HALF = 10.0, 50.0, 6.0
NOZZLE_Z = 14.0


# --- meshes ---------------------------------------------------------------------------

class Mesh:
    def __init__(self, name):
        self.name, self.v, self.f = name, [], []

    def quad(self, a, b, c, d):
        """A planar quad a-b-c-d, counter-clockwise seen from its front."""
        i = len(self.v)
        self.v += [a, b, c, d]
        self.f += [(i, i + 1, i + 2), (i, i + 2, i + 3)]

    def tri(self, a, b, c):
        i = len(self.v)
        self.v += [a, b, c]
        self.f.append((i, i + 1, i + 2))

    def write(self, path):
        with open(path + ".tmp", "w") as out:
            out.write("# %s: synthetic launch-pad surface made by make_pad.py (metres)\n" % self.name)
            out.write("o %s\n" % self.name)
            for x, y, z in self.v:
                out.write("v %.6f %.6f %.6f\n" % (x, y, z))
            for a, b, c in self.f:
                out.write("f %d %d %d\n" % (a + 1, b + 1, c + 1))
        os.replace(path + ".tmp", path)


def box_walls(m, x0, x1, y0, y1, z0, z1, top=True):
    """Outward-facing sides (and top) of an axis-aligned box."""
    m.quad((x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1))  # -y
    m.quad((x1, y1, z0), (x0, y1, z0), (x0, y1, z1), (x1, y1, z1))  # +y
    m.quad((x0, y1, z0), (x0, y0, z0), (x0, y0, z1), (x0, y1, z1))  # -x
    m.quad((x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1))  # +x
    if top:
        m.quad((x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1))


def deck():
    m = Mesh("deck")
    D, H, z = DECK_HALF, HOLE_HALF, DECK_Z
    # the top, as four rectangles around the opening (normals up)
    m.quad((-D, -D, z), (D, -D, z), (D, -H, z), (-D, -H, z))
    m.quad((-D, H, z), (D, H, z), (D, D, z), (-D, D, z))
    m.quad((-D, -H, z), (-H, -H, z), (-H, H, z), (-D, H, z))
    m.quad((H, -H, z), (D, -H, z), (D, H, z), (H, H, z))
    box_walls(m, -D, D, -D, D, 0.0, z, top=False)  # outer sides, facing out
    # trench walls under the opening (the side a body meets them from does not
    # matter to the rebound); the +x one is open below 6 m, where the exhaust
    # leaves along the ground
    m.quad((-H, -H, 0), (-H, H, 0), (-H, H, z), (-H, -H, z))
    m.quad((H, H, 0), (-H, H, 0), (-H, H, z), (H, H, z))
    m.quad((-H, -H, 0), (H, -H, 0), (H, -H, z), (-H, -H, z))
    m.quad((H, -H, 6.0), (H, H, 6.0), (H, H, z), (H, -H, z))
    return m


def tower():
    m = Mesh("tower")
    box_walls(m, -4.0, 4.0, -24.0, -16.0, DECK_Z, 90.0)
    return m


def vehicle(n=48):
    m = Mesh("vehicle")
    r, z0, z1, z2 = 3.7, NOZZLE_Z, 75.0, 85.0
    ring = [(r * math.cos(2 * math.pi * k / n), r * math.sin(2 * math.pi * k / n)) for k in range(n + 1)]
    for k in range(n):
        (xa, ya), (xb, yb) = ring[k], ring[k + 1]
        m.quad((xa, ya, z0), (xb, yb, z0), (xb, yb, z1), (xa, ya, z1))
        m.tri((xa, ya, z1), (xb, yb, z1), (0.0, 0.0, z2))
        m.tri((0.0, 0.0, z0), (xb, yb, z0), (xa, ya, z0))
    return m


# --- flow -------------------------------------------------------------------------------

def surface_height(x, y):
    on_deck = (np.abs(x) <= DECK_HALF) & (np.abs(y) <= DECK_HALF) & ~((np.abs(x) < HOLE_HALF) & (np.abs(y) < HOLE_HALF))
    return np.where(on_deck, DECK_Z, 0.0)


def flow(x, y, z):
    """Gas velocity (u, v, w) [m/s] and temperature [K] at the points."""
    zs = np.maximum(z - surface_height(x, y), 0.0)
    u = 9.0 * np.power(np.maximum(zs, 0.05) / 10.0, 1.0 / 7.0)
    v = np.zeros_like(x)
    w = np.zeros_like(x)
    T = np.full_like(x, T_INF)
    r = np.hypot(x, y)
    # the plume: down the axis below the nozzle
    below = np.clip(NOZZLE_Z - z, 0.0, None)
    radius = 2.2 + 0.12 * below
    core = np.exp(-(r / radius) ** 2) * (z <= NOZZLE_Z)
    fade = np.clip(z / 3.0, 0.0, 1.0)  # turned at the trench floor
    w -= 260.0 * core * fade
    T += 1400.0 * core
    # the trench jet along the ground towards +x
    jet = np.exp(-(y / 6.0) ** 2) * np.exp(-(z / 5.0) ** 2) * (x > 0) * np.clip(x / 6.0, 0.0, 1.0)
    u += 80.0 * jet / (1.0 + x / 35.0)
    T += 600.0 * jet / (1.0 + x / 20.0)
    # entrainment towards the plume above the deck
    ent = 4.0 * np.exp(-((z - 20.0) / 12.0) ** 2) * np.clip(r / 4.0, 0.0, 1.0) / (1.0 + (r / 15.0) ** 2)
    u -= ent * np.divide(x, r, out=np.zeros_like(x), where=r > 0)
    v -= ent * np.divide(y, r, out=np.zeros_like(y), where=r > 0)
    return u, v, w, T


def stretched(lo, hi, n, focus, ratio):
    """n nodes from lo to hi, cells about `ratio` times finer near `focus`."""
    s = np.linspace(0.0, 1.0, n)
    f = (focus - lo) / (hi - lo)
    # nodes equally spaced in the integral of a resolution that is `ratio` times
    # higher within about 0.12 of the span of `focus`
    xs = np.linspace(0.0, 1.0, 4001)
    dens = ratio - (ratio - 1.0) * np.exp(-((xs - f) / 0.12) ** 2)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (1 / dens[1:] + 1 / dens[:-1]) * np.diff(xs))])
    cum /= cum[-1]
    return lo + (hi - lo) * np.interp(s, cum, xs)


def block(xs, ys, zs):
    Z, Y, X = np.meshgrid(zs, ys, xs, indexing="ij")  # i fastest when flattened in C order
    return X.ravel(), Y.ravel(), Z.ravel(), (len(xs), len(ys), len(zs))


def record(out, data):
    out.write(struct.pack("<i", len(data)))
    out.write(data)
    out.write(struct.pack("<i", len(data)))


def write_plot3d(dirname, blocks):
    grid, q = os.path.join(dirname, "flow.xyz"), os.path.join(dirname, "flow.q")
    with open(grid + ".tmp", "wb") as g, open(q + ".tmp", "wb") as f:
        for out in (g, f):
            record(out, struct.pack("<i", len(blocks)))
            record(out, b"".join(struct.pack("<3i", *b[3]) for b in blocks))
        for x, y, z, dims in blocks:
            record(g, np.concatenate([x, y, z]).astype("<f4").tobytes())
            u, v, w, T = flow(x, y, z)
            rho = P_INF / (R_GAS * T)
            e0 = P_INF / (GAMMA - 1.0) + 0.5 * rho * (u * u + v * v + w * w)
            s = RHO_INF * A_INF
            qs = [rho / RHO_INF, rho * u / s, rho * v / s, rho * w / s, e0 / (RHO_INF * A_INF ** 2)]
            # the header's free-stream Mach: the median on the block's outer faces,
            # which is what dtraj's free-stream check compares it with
            speed = np.sqrt(u * u + v * v + w * w).reshape(dims[::-1])
            a = np.sqrt(GAMMA * R_GAS * T).reshape(dims[::-1])
            mach = speed / a
            faces = np.concatenate([m.ravel() for m in (mach[0], mach[-1], mach[:, 0], mach[:, -1], mach[:, :, 0],
                                                        mach[:, :, -1])])
            record(f, struct.pack("<4f", float(np.median(faces)), 0.0, 0.0, 0.0))  # mach, alpha, re, time
            record(f, np.concatenate(qs).astype("<f4").tobytes())
    os.replace(grid + ".tmp", grid)
    os.replace(q + ".tmp", q)


# --- aero -------------------------------------------------------------------------------

def foam_plate(path, a=0.30, b=0.20, c=0.03, cd=1.17, damping=-0.5):
    """Per-axis cross-flow drag of a box a x b x c (body x, y, z), reference area a b."""
    S = a * b
    S_axis = (b * c / S, a * c / S, 1.0)  # face areas normal to x, y, z over S
    alphas = list(range(-180, 181, 15))
    betas = list(range(-90, 91, 15))
    tables = {k: [] for k in ("CX", "CY", "CZ")}
    for beta in betas:
        for alpha in alphas:
            al, be = math.radians(alpha), math.radians(beta)
            # relative wind in body axes (docs/conventions.md 6): the body moves along +u
            uhat = (math.cos(al) * math.cos(be), math.sin(be), math.sin(al) * math.cos(be))
            for k, name in enumerate(("CX", "CY", "CZ")):
                tables[name].append(-cd * S_axis[k] * uhat[k] * abs(uhat[k]))
    with open(path + ".tmp", "w") as out:
        out.write("dtraj-aero 1\n")
        out.write("# Foam insulation plate %.0f x %.0f x %.0f cm: per-axis cross-flow drag, synthetic.\n"
                  % (a * 100, b * 100, c * 100))
        out.write("# Made by examples/pad/make_pad.py; format: docs/aero_format.md.\n")
        out.write("shape box %g x %g x %g m\n" % (a, b, c))
        out.write("provenance per-axis cross-flow drag Cd = %g (flat plate broadside), face areas over S = a b; "
                  "damping %g per rad (make_pad.py)\n" % (cd, damping))
        out.write("units SI\nref_area %.10g\nref_length %.10g\nref_point 0 0 0\n" % (S, a))
        out.write("alpha_deg %d\n  %s\n" % (len(alphas), " ".join(map(str, alphas))))
        out.write("beta_deg %d\n  %s\n" % (len(betas), " ".join(map(str, betas))))
        out.write("mach 1  0\n")
        for name in ("CX", "CY", "CZ"):
            out.write("%s table\n" % name)
            vals = tables[name]
            for i in range(0, len(vals), len(alphas)):
                out.write("  " + " ".join("%.12g" % v for v in vals[i:i + len(alphas)]) + "\n")
        for name in ("Cl", "Cm", "Cn"):
            out.write("%s constant 0\n" % name)
        for name in ("Clp", "Cmq", "Cnr"):
            out.write("%s constant %g\n" % (name, damping))
    os.replace(path + ".tmp", path)


def main():
    outdir = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    os.makedirs(outdir, exist_ok=True)
    for m in (deck(), tower(), vehicle()):
        m.write(os.path.join(outdir, m.name + ".obj"))
    b1 = block(stretched(-120.0, 220.0, 41, 0.0, 4.0), stretched(-120.0, 120.0, 31, 0.0, 4.0),
               stretched(0.0, 130.0, 21, 0.0, 6.0))
    b2 = block(stretched(-14.0, 80.0, 41, 0.0, 2.5), np.linspace(-14.0, 14.0, 17), np.linspace(0.0, 22.0, 15))
    write_plot3d(outdir, [b1, b2])
    foam_plate(os.path.join(outdir, "foam_plate.aero"))
    print("make_pad: wrote deck.obj tower.obj vehicle.obj flow.xyz flow.q foam_plate.aero in", outdir)


if __name__ == "__main__":
    main()
