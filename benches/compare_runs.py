#!/usr/bin/env python3
"""Two coupled runs of one roof that differ in a numerical setting (the CFD step, the coupling
interval), compared over the time both reached: is the cheaper setting's drift the same within
the noise of the inflow's random grains?

    python3 benches/compare_runs.py --a DIR --b DIR --label-a TEXT --label-b TEXT
        --scene FILE --out FILE.md [--every 1.0]

- Time series (each run's diagnostics, from diagnostics.csv or its newest checkpoint): grains on the roof, airborne, inserted, the mean
  kinetic energy, every `every` seconds, b's value against a's (a interpolated linearly to b's
  time). A count is "within noise" when the two differ by at most 3 sqrt(n_a + n_b): two
  independent Poisson counts of the same mean differ by more only 0.3 % of the time.
- The roof's grains at the last snapshot time both runs wrote (snap-*.h5, times within
  `--snapshot-tolerance`, since the runs' CFD steps differ): a histogram of x over
  the lower roof in bins of 0.25 H, H the step (higher minus lower roof height), counting grains
  within 0.3 m above the lower roof. The chi-square of the difference, sum (n_a - n_b)^2 /
  (n_a + n_b) over bins with grains, against its number of degrees of freedom: for two
  independent draws of one distribution its mean is the number of bins and its standard
  deviation sqrt(2 bins). More than 3 of those above fails; below is no failure (runs that share
  their random inflow are closer than independent draws).

Both runs must be of the same scene apart from the setting compared; the grains are counted as
simulated (parcels when coarse-grained), which is the count the Poisson noise refers to.
"""

from __future__ import annotations

import argparse
import bisect
import csv
import glob
import math
import os
import tomllib

import h5py
import numpy as np


def series(run: str) -> dict[str, list[float]]:
    """The run's diagnostics: diagnostics.csv (written when a segment ends), or, where the newest
    checkpoint holds more rows (a run still going), that checkpoint's diagnostics group."""
    cols: dict[str, list[float]] = {"time": []}
    path = os.path.join(run, "diagnostics.csv")
    if os.path.exists(path):
        with open(path) as f:
            rows = list(csv.reader(f))
        names = [h.split(" [")[0] for h in rows[0]]
        cols = {n: [float(r[k]) for r in rows[1:]] for k, n in enumerate(names)}
    ckpts = sorted(glob.glob(os.path.join(run, "ckpt-*.h5")))
    if ckpts:
        with h5py.File(ckpts[-1], "r") as f:
            g = f["diagnostics"]
            if len(g["time"]) > len(cols["time"]):
                cols = {n: [float(v) for v in g[n][...]] for n in g}
    return cols


def at(cols: dict[str, list[float]], name: str, t: float) -> float:
    ts = cols["time"]
    k = bisect.bisect_left(ts, t)
    if k <= 0:
        return cols[name][0]
    if k >= len(ts):
        return cols[name][-1]
    t0, t1 = ts[k - 1], ts[k]
    v0, v1 = cols[name][k - 1], cols[name][k]
    return v0 + (v1 - v0) * (t - t0) / (t1 - t0)


def snapshots(run: str) -> list[tuple[float, str]]:
    out = []
    for p in glob.glob(os.path.join(run, "snap-*.h5")):
        with h5py.File(p, "r") as f:
            out.append((float(f["clock"].attrs["time_s"]), p))
    return sorted(out)


def last_common(a: list[tuple[float, str]], b: list[tuple[float, str]], tol_s: float):
    """The latest pair of snapshots, one per run, at the same time within `tol_s` (the runs'
    CFD steps differ, so their snapshot times do too)."""
    best = None
    for ta, pa in a:
        for tb, pb in b:
            if abs(ta - tb) <= tol_s and ta > 0.0:
                best = (ta, pa, tb, pb)
    return best


def roof_histogram(path: str, g: dict) -> tuple[np.ndarray, np.ndarray]:
    x0 = g["lower_roof_x_m"]
    x1 = x0 + g["lower_roof_length_m"]
    z0 = g["lower_roof_height_m"]
    step = g["higher_roof_height_m"] - z0
    edges = np.arange(x0, x1 + 1e-9, 0.25 * step)
    if edges[-1] < x1 - 1e-9:
        edges = np.append(edges, x1)
    with h5py.File(path, "r") as f:
        p = f["particles/position"][...]
    on = p[(p[:, 2] >= z0) & (p[:, 2] <= z0 + 0.3) & (p[:, 0] >= x0) & (p[:, 0] <= x1)]
    h, _ = np.histogram(on[:, 0], bins=edges)
    return h, edges


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--a", required=True, help="run folder of the reference setting")
    ap.add_argument("--b", required=True, help="run folder of the setting tested")
    ap.add_argument("--label-a", required=True)
    ap.add_argument("--label-b", required=True)
    ap.add_argument("--scene", required=True, help="the scene (for the roof's geometry)")
    ap.add_argument("--out", required=True, help="markdown file to write")
    ap.add_argument("--every", type=float, default=1.0, help="seconds between compared times")
    ap.add_argument("--snapshot-tolerance", type=float, default=2e-3,
                    help="largest difference of two snapshot times taken as the same [s]")
    a = ap.parse_args()

    with open(a.scene, "rb") as f:
        geometry = tomllib.load(f)["geometry"]
    sa, sb = series(a.a), series(a.b)
    t_end = min(sa["time"][-1], sb["time"][-1])
    lines = [
        f"# {a.label_b} against {a.label_a}",
        "",
        f"Written by `benches/compare_runs.py` from `{a.a}` ({a.label_a}) and `{a.b}` "
        f"({a.label_b}), over the {t_end:.2f} s both reached. Counts are simulated grains "
        "(parcels when coarse-grained); two counts are within noise when they differ by at most "
        "3 sqrt(n_a + n_b).",
        "",
        "| t [s] | on roof a | on roof b | airborne a | airborne b | inserted a | inserted b "
        "| mean KE a [J] | mean KE b [J] | counts within noise |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    all_ok = True
    t = a.every
    while t <= t_end + 1e-9:
        row = [f"{t:.1f}"]
        ok = True
        for name in ("particles_on_roof", "particles_airborne", "particles_inserted"):
            va, vb = at(sa, name, t), at(sb, name, t)
            row += [f"{va:.0f}", f"{vb:.0f}"]
            ok &= abs(va - vb) <= 3.0 * math.sqrt(max(va + vb, 1.0))
        ka, kb = at(sa, "ke_mean_j", t), at(sb, "ke_mean_j", t)
        row += [f"{ka:.3e}", f"{kb:.3e}", "yes" if ok else "**no**"]
        all_ok &= ok
        lines.append("| " + " | ".join(row) + " |")
        t += a.every

    # Time means over the second half, with the scatter of their `every`-long windows.
    half = 0.5 * t_end
    for name, what in (("ke_mean_j", "mean kinetic energy [J]"),
                       ("particles_airborne", "airborne grains")):
        stats = []
        for cols in (sa, sb):
            ts, vs = np.array(cols["time"]), np.array(cols[name])
            edges = np.arange(half, t_end + 1e-9, a.every)
            means = [vs[(ts > lo) & (ts <= hi)].mean() for lo, hi in zip(edges[:-1], edges[1:])
                     if np.any((ts > lo) & (ts <= hi))]
            if len(means) >= 2:
                stats.append((float(np.mean(means)), float(np.std(means, ddof=1)) / math.sqrt(len(means)), len(means)))
        if len(stats) == 2:
            (ma, ea, n), (mb, eb, _) = stats
            z = (mb - ma) / math.sqrt(ea * ea + eb * eb) if ea + eb > 0 else float("inf")
            lines += [
                "",
                f"Time mean of the {what} over {half:.2f}-{t_end:.2f} s: a {ma:.4g}, b {mb:.4g} "
                f"(b/a {mb / ma:.2f}); the difference is {z:+.1f} standard errors of the means of "
                f"{n} windows of {a.every:g} s each (reported, not judged: the windows of one run "
                "are correlated, and one realisation each cannot separate a bias of the setting "
                "from the scatter of the drift).",
            ]
    for label, run in ((a.label_a, a.a), (a.label_b, a.b)):
        cost = os.path.join(run, "cost.tsv")
        if os.path.exists(cost):
            with open(cost) as f:
                rows = list(csv.DictReader(f, delimiter="\t"))
            span = sum(float(r["t_end_s"]) - float(r["t_start_s"]) for r in rows)
            wall = sum(float(r["wall_s"]) for r in rows)
            air = sum(float(r["air_s"]) for r in rows)
            if span > 0:
                lines.append(f"- cost of {label}: {wall / span:.0f} s of wall per simulated s "
                             f"(air {air / span:.0f}) over {span:.2f} s (its cost.tsv)")
    pair = last_common(snapshots(a.a), snapshots(a.b), a.snapshot_tolerance)
    lines.append("")
    if pair:
        ts, path_a, tb, path_b = pair
        ha, edges = roof_histogram(path_a, geometry)
        hb, _ = roof_histogram(path_b, geometry)
        used = (ha + hb) > 0
        chi2 = float(np.sum((ha[used] - hb[used]) ** 2 / (ha[used] + hb[used])))
        dof = int(np.sum(used))
        z = (chi2 - dof) / math.sqrt(2.0 * dof) if dof else float("nan")
        lines += [
            f"Grains within 0.3 m above the lower roof at t = {ts:.4f} s (a) and {tb:.4f} s "
            f"(b), per 0.25 H of x "
            f"(a / b): " + ", ".join(f"{p:.0f}/{q:.0f}" for p, q in zip(ha, hb)) + ".",
            "",
            f"Chi-square of the difference {chi2:.1f} over {dof} bins: "
            f"{z:+.1f} standard deviations from two independent draws of one distribution"
            + (" (below it: the runs share the inflow's random sequence, so they are closer "
               "than independent draws)" if z < -1.0 else "")
            + ".",
            "",
        ]
        all_ok &= z <= 3.0
    else:
        lines += ["No snapshot time is common to both runs.", ""]
    verdict = "the same within noise" if all_ok else "**not** the same within noise"
    lines.append(f"Verdict: {a.label_b} gives a drift {verdict} as {a.label_a} over {t_end:.2f} s.")
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
