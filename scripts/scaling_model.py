#!/usr/bin/env python3
"""The efficiency of distributed runs up to many ranks, modelled from measured figures
(docs/performance.md, "Scaling model").

Usage: scaling_model.py PARTITION.json --point-step-ns C [--latency-us A] [--bandwidth-gbps B]
                        [--csv-interval K] [--weak-points N] [--exact-sum-ns S]

PARTITION.json is `lsma partition DECK --ranks 1,2,4,...,1024 --json PARTITION.json`: the
partition each rank count gets (the halo of every rank, counted, not modelled). C is the
measured cost of one point's step on one core [ns]; A and B the measured MPI latency and
bandwidth (bench/bench_mpi_pingpong.cpp). Per step, on p ranks with n = N/p points each:
  compute   C (n + g + b): every local point's force (the ghosts' too, computed and
            discarded), and the boundary points' again after the exchange (g ghosts, b
            boundary points of the busiest rank);
  halo      m A + s / B: m messages to the neighbour ranks, s bytes (the busiest rank's);
            overlapped with the first force pass, so only max(0, halo - C (n - b)) shows;
  rows      every K steps each rank adds the ledger's terms of its n points exactly (three
            per point: two kinetic, one elastic; S ns each, bench/bench_sums.cpp) and the
            ranks reduce their sums in one MPI_Allreduce of 5 x 70 + 1 int64 words (2 808
            bytes, log2 p rounds of A + 2808 / B): (3 S n + ceil(log2 p) (A + 2808 / B)) / K
            (docs/parallel.md, "Global sums").
Strong scaling (N fixed, the partition's): E(p) = T(1) / (p T(p)). Weak scaling (n fixed):
the halo of n points at the partition's measured ratios g / sqrt(n), b / sqrt(n) of the same
rank count.
Prints two markdown tables.
"""
import argparse
import json
import math


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("partition")
    ap.add_argument("--point-step-ns", type=float, required=True)
    ap.add_argument("--latency-us", type=float, default=1.4)
    ap.add_argument("--bandwidth-gbps", type=float, default=2.2)
    ap.add_argument("--csv-interval", type=int, default=100)
    ap.add_argument("--weak-points", type=float, default=1e6)
    ap.add_argument("--exact-sum-ns", type=float, default=3.0)
    a = ap.parse_args()
    rows = json.load(open(a.partition))
    c = a.point_step_ns * 1e-9
    alpha = a.latency_us * 1e-6
    beta = a.bandwidth_gbps * 1e9

    def step_time(n, g, b, m, s, p):
        compute = c * (n + (g + b if p > 1 else 0))
        halo = m * alpha + s / beta if p > 1 else 0.0
        exposed = max(0.0, halo - c * (n - b))
        sums = 3 * n * a.exact_sum_ns * 1e-9
        reduce = math.ceil(math.log2(p)) * (alpha + 2808 / beta) if p > 1 else 0.0
        return compute, halo, exposed, (sums + reduce) / a.csv_interval

    base = rows[0]
    assert base["ranks"] == 1, "the partition list starts with --ranks 1"
    N = base["points"]
    t1 = sum(step_time(N, 0, 0, 0, 0, 1)[i] for i in (0, 2, 3))
    print(f"Strong scaling, N = {N} points, rows every {a.csv_interval} steps "
          f"(C = {a.point_step_ns} ns, A = {a.latency_us} us, B = {a.bandwidth_gbps} GB/s)\n")
    print("| ranks | points per rank | ghosts | neighbours | halo bytes | compute [us] | halo [us] "
          "| exposed [us] | rows [us] | E | E without rows |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    ratios = {}
    for r in rows:
        p = r["ranks"]
        n, g, b = r["owned"]["max"], r["ghosts"]["max"], r["boundary"]["max"]
        m, s = r["neighbour_ranks"]["max"], r["max_rank_bytes_per_step"]
        compute, halo, exposed, rowt = step_time(n, g, b, m, s, p)
        tp = compute + exposed + rowt
        t1_no_rows = c * N
        print(f"| {p} | {n} | {g} | {m} | {s} | {compute * 1e6:.1f} | {halo * 1e6:.1f} "
              f"| {exposed * 1e6:.1f} | {rowt * 1e6:.1f} | {t1 / (p * tp):.3f} "
              f"| {t1_no_rows / (p * (compute + exposed)):.3f} |")
        if p > 1:
            ratios[p] = (g / math.sqrt(N / p), b / math.sqrt(N / p), m)
    n = a.weak_points
    print(f"\nWeak scaling, {n:.0f} points per rank, rows every {a.csv_interval} steps\n")
    print("| ranks | total points | ghosts | compute [ms] | exposed halo [us] | rows [ms] | E "
          "| E without rows |")
    print("|---|---|---|---|---|---|---|---|")
    t1 = sum(step_time(n, 0, 0, 0, 0, 1)[i] for i in (0, 2, 3))
    for p in [1] + sorted(ratios):
        kg, kb, m = ratios.get(p, (0, 0, 0))
        g, b = kg * math.sqrt(n), kb * math.sqrt(n)
        s = g * 3 * 8  # what the busiest rank receives, about what it sends
        compute, halo, exposed, rowt = step_time(n, g, b, m, s, p)
        print(f"| {p} | {n * p:.3g} | {g:.0f} | {compute * 1e3:.2f} | {exposed * 1e6:.1f} "
              f"| {rowt * 1e3:.3f} | {t1 / (compute + exposed + rowt):.3f} "
              f"| {c * n / (compute + exposed):.3f} |")


if __name__ == "__main__":
    main()
