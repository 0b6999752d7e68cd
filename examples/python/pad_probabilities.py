#!/usr/bin/env python3
"""A small launch pad built in Python: fly a debris ensemble, print the hit
probabilities and draw where the debris strikes, without any files in between.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/pad_probabilities.py [--samples N] [--out impacts.png]

The scene is made here with NumPy (a deck at 10 m, the umbilical tower beside
the vehicle, the vehicle as a 24-sided prism, the scenes of examples/pad in
simpler form); the debris are ice balls (a sphere table made in memory) and
foam plates (the pad demo's table); the plume and ground wind are the pad
demo's CFD field. The scenario is the case file's sections as Python dicts
(docs/case_format.md); dtraj.scenario_text(scenario) prints it as a case file.
"""

import argparse
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
PAD = ROOT / "examples" / "pad"
try:
    import dtraj
except ImportError:  # run from a checkout without PYTHONPATH: the build's package
    sys.path.insert(0, str(ROOT / "build" / "python"))
    import dtraj

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt
import numpy as np


def box(name, lo, hi):
    """An axis-aligned box, its faces counter-clockwise seen from outside."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    v = [[x, y, z] for z in (z0, z1) for y in (y0, y1) for x in (x0, x1)]  # vertex i: bits x, y, z
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    return dtraj.mesh(name, v, [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))])


def prism(name, radius, z0, z1, n=24):
    """The side and top of an n-sided prism about the z axis."""
    phi = np.linspace(0, 2 * np.pi, n, endpoint=False)
    ring = np.c_[radius * np.cos(phi), radius * np.sin(phi)]
    v = np.r_[np.c_[ring, np.full(n, z0)], np.c_[ring, np.full(n, z1)], [[0, 0, z1]]]
    side = [t for i in range(n) for t in ((i, (i + 1) % n, n + (i + 1) % n), (i, n + (i + 1) % n, n + i))]
    top = [(n + i, n + (i + 1) % n, 2 * n) for i in range(n)]
    return dtraj.mesh(name, v, side + top)


def pad_scenario(samples, seed):
    deck = dtraj.mesh("deck", [[-50, -50, 10], [50, -50, 10], [50, 50, 10], [-50, 50, 10]], [[0, 1, 2], [0, 2, 3]])
    ice = dtraj.sphere_aero(cd=0.47, diameter=0.1)  # drag only, every Mach number
    return {
        "name": "pad_python",
        "debris": [
            {"name": "ice", "aero": ice, "mass": 0.471, "inertia": [4.71e-4] * 3},
            {"name": "foam", "aero": dtraj.read_aero(PAD / "foam_plate.aero"), "mass": 0.072,
             "inertia": [2.454e-4, 5.454e-4, 7.8e-4]},
        ],
        "environment": {"atmosphere": "us76",
                        "wind": {"model": "power_law", "velocity": [9.0, 0, 0], "ref_height": 10.0,
                                 "exponent": 1 / 7}},
        "field": {"format": "plot3d", "grid": PAD / "flow.xyz", "solutions": [PAD / "flow.q"],
                  "reference": {"pressure": 101325.0, "temperature": 288.15}},
        "surfaces": [
            {"name": "deck", "mesh": deck, "role": "rebound", "rebound": {"e": 0.35, "tangential": "friction", "mu": 0.4, "v_rest": 0.5}},
            {"name": "tower", "mesh": box("tower", (-4, -24, 10), (4, -16, 90)), "role": "rebound",
             "rebound": {"e": 0.5, "tangential": "friction", "mu": 0.3, "v_rest": 0.5}},
            {"name": "vehicle", "mesh": prism("vehicle", 3.7, 14, 75), "role": "target"},
        ],
        "integrator": {"method": "rk4_doubling", "dt": 0.005, "dt_min": 1e-5, "dt_max": 0.05, "steps_per_cell": 1,
                       "abs_tol": {"position": 1e-4, "velocity": 1e-4, "attitude": 1e-5, "rate": 1e-3},
                       "rel_tol": 1e-5},
        "end": {"t_max": 20.0, "box_min": [-150, -150, -1], "box_max": [400, 150, 200]},
        "initial": {"id": "tower_30m", "position": [0, -15.6, 30], "velocity": [0, 2, 0], "debris": "ice"},
        "monte_carlo": {"samples": samples, "seed": seed, "downrange": [1, 0, 0]},
        "dispersions": {
            "position": {"x": {"dist": "uniform", "min": -3.5, "max": 3.5},
                         "z": {"dist": "uniform", "min": -20, "max": 40}},  # shed anywhere from 10 to 70 m
            "velocity": {"y": {"dist": "truncated_normal", "mean": 0, "sd": 1.5, "min": -1.9, "max": 6}},
            "attitude": "uniform",
            "rate_magnitude": {"dist": "truncated_normal", "mean": 180, "sd": 120, "min": 0, "max": 720},
            "rate_direction": "uniform",
            "debris": {"names": ["ice", "foam"], "weights": [0.6, 0.4]},
        },
        "statistics": {"bin": 2.0},
        "output": {"history": False, "paraview": False},
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=10_000, help="ensemble size (default 10000)")
    ap.add_argument("--seed", type=int, default=20261224, help="Monte Carlo seed")
    ap.add_argument("--threads", type=int, default=0, help="engine threads (0: all cores)")
    ap.add_argument("--out", default="pad_impacts.png", help="the impact map (PNG)")
    args = ap.parse_args()

    case = dtraj.scenario(pad_scenario(args.samples, args.seed))  # checked as a case file is

    def progress(p):
        print(f"\r{p.done}/{p.total} samples, {p.elapsed_s:.1f} s", end="", file=sys.stderr)

    result = dtraj.run(case, threads=args.threads, progress=progress)
    print(file=sys.stderr)
    print(f"{result.finished} samples in {result.seconds:.2f} s")

    # hit probabilities over all samples, with their 95 % Wilson intervals
    p = result.probabilities.to_pandas()
    hits = p[(p.group == "all") & (p.event == "hit")]
    print(hits[["name", "p", "lo95", "hi95", "count"]].astype({"count": int}).to_string(index=False))

    # the impact map: every surface contact (coloured by surface) and every end on the ground
    events, summary = result.events, result.summary
    fig, ax = plt.subplots(figsize=(7, 6))
    for surface in dict.fromkeys(events["surface"]):
        on = events["surface"] == surface
        ax.scatter(events["x_m"][on], events["y_m"][on], s=2, alpha=0.4, label=f"{surface} ({on.sum()})")
    ground = summary["end_reason"] == "ground"
    ax.scatter(summary["x_m"][ground], summary["y_m"][ground], s=2, alpha=0.4, c="k",
               label=f"ground ends ({np.count_nonzero(ground)})")
    ax.set(xlabel="x [m] (downwind)", ylabel="y [m]", aspect="equal",
           title=f"a pad built in Python: where {result.finished} pieces of debris strike")
    ax.legend(markerscale=5, fontsize="small")
    fig.savefig(args.out, dpi=120, bbox_inches="tight")
    print(f"impact map: {args.out}")


if __name__ == "__main__":
    main()
