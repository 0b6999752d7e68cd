#!/usr/bin/env python3
"""The launch-pad demo from Python: fly the pad's debris ensemble, print the hit
probabilities and draw where the debris strikes, without any files in between.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/pad_probabilities.py [--samples N] [--out impacts.png]

The case is examples/pad/case.toml, changed in code: the ensemble size (10,000
by default), and the seed with --seed.
"""

import argparse
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
try:
    import dtraj
except ImportError:  # run from a checkout without PYTHONPATH: the build's package
    sys.path.insert(0, str(ROOT / "build" / "python"))
    import dtraj

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=10_000, help="ensemble size (default 10000)")
    ap.add_argument("--seed", type=int, help="Monte Carlo seed (default: the case's)")
    ap.add_argument("--threads", type=int, default=0, help="engine threads (0: all cores)")
    ap.add_argument("--out", default="pad_impacts.png", help="the impact map (PNG)")
    args = ap.parse_args()

    case = dtraj.load_case(ROOT / "examples" / "pad" / "case.toml")
    case.samples = args.samples
    if args.seed is not None:
        case.seed = args.seed

    def progress(p):
        print(f"\r{p.done}/{p.total} samples, {p.elapsed_s:.1f} s", end="", file=sys.stderr)

    result = dtraj.run(case, threads=args.threads, progress=progress)
    print(file=sys.stderr)
    print(f"{result.finished} samples in {result.seconds:.2f} s")

    # hit and zone probabilities over all samples, with their 95 % Wilson intervals
    p = result.probabilities.to_pandas()
    hits = p[(p.group == "all") & p.event.isin(["hit", "zone"])]
    print(hits[["event", "name", "p", "lo95", "hi95", "count"]].astype({"count": int}).to_string(index=False))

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
           title=f"pad: where {result.finished} pieces of debris strike")
    ax.legend(markerscale=5, fontsize="small")
    fig.savefig(args.out, dpi=120, bbox_inches="tight")
    print(f"impact map: {args.out}")


if __name__ == "__main__":
    main()
