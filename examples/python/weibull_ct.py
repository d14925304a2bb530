#!/usr/bin/env python3
"""Weibull-strength Monte Carlo of the dynamic compact tension test (paper §6.4).

Run (from the repository root, with the module built: docs/python.md):
    PYTHONPATH=build/python /usr/bin/python3 examples/python/weibull_ct.py --out out/weibull_ct
Options: --seeds N (default 8), --first-seed S (default 1), --modulus M (default 8),
         --out DIR (default out/weibull_ct), --threads N (default: OMP_NUM_THREADS, else one
         per core).
About 1 s per run on one thread (N seeds and one uniform-strength run).

examples/compact_tension/ct.toml is run once with uniform strength and once per seed with a
Weibull strength field: each breakable spring's critical strain eps_t times a factor
w = lambda (-ln(1 - U))^(1/m) of mean 1 (docs/fracture.md §1, "Heterogeneous strength"), U
hashed from ([fracture] weibull_seed, spring id). Per run it records the peak force on the
loaded sleeve and the deviation of the crack from the notch direction, and it writes:
    DIR/results.csv      one row per run (the uniform run first, seed "uniform")
    DIR/results.json     the same rows, the settings, and mean and standard deviation
    DIR/weibull_ct.png   the spread (peak force against deviation, histograms) and the cracks
    DIR/runs/NAME/       each run's summary.json, timeseries.csv and breaks.csv

The modulus: m = 8 gives the strength a coefficient of variation of 15 %
(sqrt(Gamma(1 + 2/m) / Gamma(1 + 1/m)^2 - 1) = 0.149), about the scatter of concrete's
tensile strength between nominally equal specimens, and a weakest of the 7905 breakable
springs at about a third of the mean. Much larger m makes every seed the uniform run; much
smaller m (m = 2 to 3, CoV 35-50 %) is a rock or a poorly mixed material, not this concrete.

Peak force: a probe `sleeve_force`, the reaction_x of the loaded sleeve (the force that the
prescribed motion exerts on the specimen along x, docs/deck.md [[probe]]), added to the
deck's probes; the peak is the largest value of its time series (sim.timeseries, the rows of
timeseries.csv, every 10 steps here); the breaks come from sim.breaks. Each run also writes
its files (DIR/runs/NAME), to be looked at or plotted again.

Crack deviation: the rows of the break log whose reference midpoint lies beyond the notch tip
(y < y_tip = 0.136 m, the notch runs down from the top edge along x = 0.1 m), all of them
(broken and released) with equal weight; a least-squares line x - x_tip = a + s (y_tip - y)
through those midpoints (lateral offset against depth); the deviation is atan(s) in degrees,
positive toward the loaded side (+x, the right sleeve pulls to +x). A straight crack down
the centre line gives 0; the mean direction of a branched crack is what the line gives.
"""
import argparse
import csv
import json
import math
import os
import sys
import time


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--seeds", type=int, default=8, help="number of Weibull seeds (default 8)")
    p.add_argument("--first-seed", type=int, default=1, help="seeds first-seed, first-seed+1, ...")
    p.add_argument("--modulus", type=float, default=8.0, help="Weibull modulus m (default 8)")
    p.add_argument("--out", default="out/weibull_ct", help="output folder")
    p.add_argument("--threads", type=int, default=None,
                   help="OpenMP threads (default: OMP_NUM_THREADS, else one per core)")
    a = p.parse_args()
    if a.seeds < 1 or a.first_seed < 0 or not a.modulus > 0 or (a.threads is not None
                                                                and a.threads < 1):
        p.error("need --seeds >= 1, --first-seed >= 0, --modulus > 0, --threads >= 1")
    return a


ARGS = parse_args()

import matplotlib  # noqa: E402

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import lsma  # noqa: E402  (it makes idle OpenMP threads wait passively, as `lsma run`)

if ARGS.threads is not None:
    lsma.set_threads(ARGS.threads)

HERE = os.path.dirname(os.path.abspath(__file__))
CT = os.path.normpath(os.path.join(HERE, "..", "compact_tension", "ct.toml"))
NOTCH_TIP = (0.1, 0.136)  # [m], examples/compact_tension/ct.geo: (W / 2, W - a)

# The deck's probes with the sleeve force added (an override cannot add a table to an array,
# so the whole [[probe]] array is given), no VTU frames (not needed here), and the time
# series every 10 steps (about 0.85 us) so that the peak is sampled finely.
BASE = {
    "probe": [{"name": "sleeve_u", "set": "sleeve_loaded", "quantity": "u"},
              {"name": "sleeve_force", "set": "sleeve_loaded", "quantity": "reaction_x"}],
    "output.vtu": False,
    "output.csv_interval": 10,
}


def crack_deviation(breaks):
    """(deviation [deg], number of midpoints fitted): the least-squares line of the module's
    docstring through the break log's midpoints beyond the notch tip."""
    x0, y0 = NOTCH_TIP
    ahead = breaks["y"] < y0
    depth, offset = y0 - breaks["y"][ahead], breaks["x"][ahead] - x0
    if len(depth) < 2 or np.ptp(depth) == 0:
        return float("nan"), int(len(depth))
    s, _ = np.polyfit(depth, offset, 1)
    return math.degrees(math.atan(s)), int(len(depth))


def run_one(name, modulus, seed, runs_dir):
    deck = lsma.Deck.load(CT)
    for key, value in BASE.items():
        deck.set(key, value)
    deck.set("fracture.weibull_modulus", modulus)
    deck.set("fracture.weibull_seed", seed)
    out = os.path.join(runs_dir, name)
    sim = lsma.Simulation(deck)
    t = time.perf_counter()
    summary = sim.run(out=out, progress=False, overwrite=True)
    seconds = time.perf_counter() - t
    ts = sim.timeseries  # the rows of timeseries.csv, recorded in memory: {column: array}
    k = int(np.argmax(ts["sleeve_force"]))
    breaks = sim.breaks
    deviation, fitted = crack_deviation(breaks)
    return {
        "seed": "uniform" if modulus == 0 else seed,
        "weibull_modulus": modulus,
        "peak_force_N": float(ts["sleeve_force"][k]),
        "peak_time_s": float(ts["time"][k]),
        "deviation_deg": deviation,
        "fitted_breaks": fitted,
        "breaks": int(len(breaks)),
        "first_break_s": float(breaks["time"][0]) if len(breaks) else float("nan"),
        "fracture_dissipation_J": summary["energy"]["fracture_dissipation"],
        "steps": summary["dynamics"]["steps"],
        "reason": summary["reason"],
        "run_dir": os.path.relpath(out, ARGS.out),
        "seconds": seconds,
    }, breaks


def plot(rows, paths, path):
    uni, mc = rows[0], rows[1:]
    f = np.array([r["peak_force_N"] for r in mc]) / 1e3
    d = np.array([r["deviation_deg"] for r in mc])
    fig, ax = plt.subplots(2, 2, figsize=(11, 9), constrained_layout=True)
    a = ax[0, 0]
    a.scatter(d, f, color="C0", label=f"Weibull m = {ARGS.modulus:g} ({len(mc)} seeds)")
    for r in mc:
        a.annotate(str(r["seed"]), (r["deviation_deg"], r["peak_force_N"] / 1e3), fontsize=7,
                   xytext=(3, 3), textcoords="offset points")
    a.errorbar(d.mean(), f.mean(), xerr=d.std(ddof=1) if len(mc) > 1 else 0,
               yerr=f.std(ddof=1) if len(mc) > 1 else 0, color="k", capsize=4, marker="s",
               label="mean ± std")
    a.scatter([uni["deviation_deg"]], [uni["peak_force_N"] / 1e3], color="C3", marker="*",
              s=120, label="uniform strength")
    a.set_xlabel("crack deviation [deg] (+: toward the loaded side)")
    a.set_ylabel("peak sleeve force [kN]")
    a.legend(fontsize=8)
    a.set_title("peak force against deviation (labels: seeds)")
    for a, v, u, label in [(ax[0, 1], f, uni["peak_force_N"] / 1e3, "peak sleeve force [kN]"),
                           (ax[1, 0], d, uni["deviation_deg"], "crack deviation [deg]")]:
        a.hist(v, bins=max(4, len(v) // 2), color="C0", alpha=0.7)
        m, s = v.mean(), v.std(ddof=1) if len(v) > 1 else 0.0
        a.axvline(m, color="k", label=f"mean {m:.3g} ± std {s:.2g}")
        a.axvspan(m - s, m + s, color="k", alpha=0.1)
        a.axvline(u, color="C3", ls="--", label=f"uniform strength {u:.3g}")
        a.set_xlabel(label)
        a.set_ylabel("seeds")
        a.yaxis.get_major_locator().set_params(integer=True)
        a.legend(fontsize=8)
    ax[0, 1].set_title("spread of the peak force")
    ax[1, 0].set_title("spread of the deviation")
    # The broken springs' reference midpoints of every run, and each run's fitted line.
    a = ax[1, 1]
    x0, y0 = NOTCH_TIP
    for i, ((x, y), r) in enumerate(zip(paths, rows)):
        c = "k" if i == 0 else f"C{(i - 1) % 10}"
        a.plot(x, y, ".", ms=2.5, color=c, label="uniform" if i == 0 else None)
        t = math.tan(math.radians(r["deviation_deg"]))
        ahead = y < y0
        if ahead.sum() >= 2 and math.isfinite(t):
            depth = y0 - y[ahead]
            off = np.polyfit(depth, x[ahead] - x0, 1)[1]  # the intercept a of the fit
            dd = np.array([0.0, depth.max()])
            a.plot(x0 + off + t * dd, y0 - dd, "-", lw=0.8, color=c)
    a.add_patch(plt.Rectangle((x0 - 0.009, y0), 0.018, 0.2 - y0, color="0.8",
                              label="notch (18 mm)"))
    a.set_xlim(0.0, 0.2)
    a.set_ylim(0.0, 0.2)
    a.set_aspect("equal")
    a.set_xlabel("x [m]")
    a.set_ylabel("y [m]")
    a.legend(fontsize=8, loc="lower left")
    a.set_title("broken springs and the fitted lines (loaded side: +x)")
    fig.suptitle(f"Dynamic compact tension, v = 0.304 m/s: Weibull strength m = {ARGS.modulus:g}")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    os.makedirs(ARGS.out, exist_ok=True)
    runs_dir = os.path.join(ARGS.out, "runs")
    seeds = list(range(ARGS.first_seed, ARGS.first_seed + ARGS.seeds))
    rows, paths = [], []
    for name, m, seed in [("uniform", 0.0, 1)] + [(f"seed_{s:03d}", ARGS.modulus, s)
                                                  for s in seeds]:
        r, b = run_one(name, m, seed, runs_dir)
        rows.append(r)
        paths.append((b["x"], b["y"]))
        print(f"  {name:>9}: peak {r['peak_force_N']:8.1f} N at {r['peak_time_s'] * 1e6:6.1f} us, "
              f"deviation {r['deviation_deg']:6.2f} deg, {r['breaks']:4d} breaks, "
              f"{r['reason']} ({r['seconds']:.1f} s)", file=sys.stderr)
    mc = rows[1:]
    stats = {}
    for k in ["peak_force_N", "deviation_deg", "breaks", "fracture_dissipation_J"]:
        v = np.array([r[k] for r in mc], dtype=float)
        stats[k] = {"mean": float(v.mean()), "std": float(v.std(ddof=1)) if len(v) > 1 else 0.0,
                    "min": float(v.min()), "max": float(v.max())}
    cols = ["seed", "weibull_modulus", "peak_force_N", "peak_time_s", "deviation_deg",
            "fitted_breaks", "breaks", "first_break_s", "fracture_dissipation_J", "steps",
            "reason", "run_dir"]
    with open(os.path.join(ARGS.out, "results.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=cols, extrasaction="ignore", lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(ARGS.out, "results.json"), "w") as fh:
        json.dump({"deck": os.path.relpath(CT, os.path.dirname(HERE)), "weibull_modulus":
                   ARGS.modulus, "seeds": seeds, "notch_tip": NOTCH_TIP, "runs": rows,
                   "uniform": rows[0], "weibull_stats": stats}, fh, indent=2)
    plot(rows, paths, os.path.join(ARGS.out, "weibull_ct.png"))

    print(f"{'seed':>8} {'peak [N]':>9} {'t_peak [us]':>11} {'dev [deg]':>9} {'breaks':>6}")
    for r in rows:
        print(f"{r['seed']!s:>8} {r['peak_force_N']:9.1f} {r['peak_time_s'] * 1e6:11.1f} "
              f"{r['deviation_deg']:9.2f} {r['breaks']:6d}")
    for k, label in [("peak_force_N", "peak force [N]"), ("deviation_deg", "deviation [deg]")]:
        s = stats[k]
        print(f"Weibull m = {ARGS.modulus:g}, {len(mc)} seeds: {label} mean {s['mean']:.4g}, "
              f"std {s['std']:.3g} (uniform {rows[0][k]:.4g})")
    print(f"wrote {ARGS.out}/results.csv, results.json, weibull_ct.png")


if __name__ == "__main__":
    main()
