#!/usr/bin/env python3
"""`make bench-dem`: snowdrift's DEM against LIGGGHTS 3.8 on the same beds, 2 threads / 2 procs.

    python3 benches/bench_dem.py [--work out/bench-dem] [--procs 2] [--repeats 5] [--deep-grains 20000]

1. A loose jittered lattice of 2,000 grains over a 0.3 m roof block (make_bed.py; the bed is
   about 5 grains, 14 mm, deep; dt = 0.075 T_R = 5.93e-6 s) is settled
   WITHOUT cohesion by both engines until the mean kinetic energy per bed grain is below
   2e-13 J (run.py's criterion); both settled beds get the solid fraction of
   benches/peers/liggghts/bedstats.py (whole bed and core box), the same code for both.
2. snowdrift's settled bed is repeated in x (tile_bed.py) to 20,000 grains and to Case 1's
   126,911 grains. Settling the full 2.7 m x 0.1 m Case 1 bed from a lattice costs hours on
   two shared cores, and a cohesionless 0.1 m deep bed on a short roof block without side
   walls slumps off it (a 4,700-grain trial lost 85 % of its grains), so the tiled beds are
   shallower than Case 1 (14 mm): more of their grains sit at the free surface with fewer
   contacts, which makes both engines' figures a little higher than on Case 1's bed.
3. The deep bed, made independently of the other two (deep_bed.py): 20,000 grains
   (--deep-grains) of the same diameters and material, released from a loose lattice about
   twice the bed's height, are poured under gravity and settled WITHOUT cohesion by LIGGGHTS
   alone (run.py's settle mode, at most --deep-settle-steps) into a box of the other beds'
   span (0.011 m, periodic in y), long enough (about 0.45 m) for a 0.1 m deep bed, with a
   floor and two side walls that LIGGGHTS gets as primitive planes (`fix wall/gran ...
   primitive type 2 zplane|xplane`), as its users set up a flat roof. snowdrift, which has no
   x-plane wall, gets the same surfaces as its ground plane and two blocks whose inner faces
   lie on those planes (dem_peer.rs); the walls are of the other beds' wall material
   (E 3e10 Pa) in both. The settled bed is cached under --work (keyed by grains, depth and
   step limit), so a rerun does not settle it again; its depth, solid fraction (bedstats.py)
   and contacts per grain (geometric overlaps, deep_bed.py) are printed.
4. On the three beds both engines run the same file for a fixed number of steps WITH cohesion
   (500 steps on 20k, 100 on case1, 2,000 on the deep bed; the deep bed starts at rest from
   LIGGGHTS's settled positions; LIGGGHTS `hertz tangential history cohesion sjkr
   rolling_friction cdt`; snowdrift hertz_mindlin + linear_area + cdt with K doubled on OUR
   side, 22,000 J/m^3, because sjkr's intersection disc is about twice our Hertz area
   pi R* delta). Restitution 0.06 in both (LIGGGHTS refuses <= 0.05). snowdrift takes its
   dashpots point-implicitly, the stages' default, at LIGGGHTS' step (DEM_IMPLICIT_DAMPING=0:
   explicitly, LIGGGHTS' scheme; the implicit ones cost more per step and pay for it by a
   longer step, which this same-step comparison does not use). Runs alternate
   ours / LIGGGHTS 2 procs / LIGGGHTS 1 proc, `repeats` times per bed, so that machine load
   hits all alike; each run's ratio is ours over the faster LIGGGHTS run (Open MPI with
   mpi_yield_when_idle, see `lig`).
5. Prints both throughputs (median) per second and per CPU-second, the contacts, the ratios
   and the solid fractions; the last line is `ratio snowdrift/liggghts: X`, X the median of
   all paired ratios (all three beds).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PEER = os.path.join(HERE, "peers", "liggghts")
sys.path.insert(0, PEER)
import bedstats  # noqa: E402
import deep_bed  # noqa: E402

CASE1_N = 126_911


def run_json(cmd, env=None):
    r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    lines = [l for l in r.stdout.splitlines() if l.startswith("{")]
    if r.returncode != 0 or not lines:
        sys.exit(f"failed ({r.returncode}): {' '.join(cmd)}\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}")
    return json.loads(lines[-1])


_OURS_EXE = []


def ours(args, threads):
    # The bench executable itself: `cargo bench` costs up to a minute per call on a busy machine.
    if not _OURS_EXE:
        # Plain flags, as the Makefile's build: --message-format=json changes rustc's flags and
        # would rebuild the library.
        r = subprocess.run(["cargo", "bench", "--no-run", "--bench", "dem_peer"], cwd=os.path.dirname(HERE),
                           capture_output=True, text=True, check=True)
        m = re.search(r"Executable .*dem_peer\.rs \((.+)\)", r.stderr)
        _OURS_EXE.append(os.path.join(os.path.dirname(HERE), m.group(1)))
    env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
    return run_json([_OURS_EXE[0]] + args, env)


def lig(args, procs):
    # Open MPI busy-polls by default; on a machine shared with other jobs a descheduled rank
    # then stalls the other one (measured here: 1.7e5 instead of 2.0e6 particle-steps/s on
    # 2 procs). Yielding when idle is the setting for an oversubscribed node.
    env = dict(os.environ, OMPI_MCA_mpi_yield_when_idle="1")
    return run_json([sys.executable, os.path.join(PEER, "run.py"), "--procs", str(procs)] + args, env)


def drop_seam_overlaps(csv_path, x0, length, span, max_ratio=0.02):
    """tile_bed.py puts copies of the settled bed side by side; grains of the slumped ends can
    then overlap across a joint (up to 0.45 r seen). Drop the downstream grain of every pair
    overlapping by more than `max_ratio` of the smaller radius, so both engines start from the
    same bed with no spurious explosion. Returns the number dropped."""
    import numpy as np

    a = np.genfromtxt(csv_path, delimiter=",", names=True)
    x, y, z, r = a["x"], a["y"], a["z"], a["radius"]
    keep = np.ones(len(x), bool)
    band = 2.5 * r.max()
    n_seams = int(round((x.max() - x0) / length)) + 1
    for c in range(1, n_seams + 1):
        xs = x0 + c * length
        idx = np.nonzero(np.abs(x - xs) < band)[0]
        idx = idx[np.argsort(x[idx], kind="stable")]
        for u, i in enumerate(idx):
            if not keep[i]:
                continue
            j = idx[u + 1:]
            j = j[keep[j]]
            dy = y[j] - y[i]
            dy -= span * np.round(dy / span)
            d = np.sqrt((x[j] - x[i]) ** 2 + dy ** 2 + (z[j] - z[i]) ** 2)
            over = (r[j] + r[i] - d) > max_ratio * np.minimum(r[i], r[j])
            keep[j[over]] = False
    k = np.nonzero(keep)[0]
    write_bed(csv_path, x[k], y[k], z[k], r[k])
    return int((~keep).sum())


def write_bed(csv_path, x, y, z, r):
    """A start file both engines read: id,x,y,z,radius [m], ids 0.., no velocities."""
    with open(csv_path, "w") as f:
        f.write("id,x,y,z,radius\n")
        for k in range(len(x)):
            f.write(f"{k},{x[k]:.9g},{y[k]:.9g},{z[k]:.9g},{r[k]:.9g}\n")


def alternate(label, bcsv, bp, d, steps, n_act, a):
    """`a.repeats` rounds of ours (2 threads) / LIGGGHTS `a.procs` procs / LIGGGHTS 1 proc on
    one bed file, each round's ratio ours over the faster LIGGGHTS run."""
    ro, rl, rl1, ratio, cpu_o, cpu_l = [], [], [], [], [], []
    for k in range(a.repeats):
        o = ours(["throughput", "--particles", bcsv, "--params", bp, "--steps", str(steps),
                  "--repeats", "1"], 2)
        l_ = lig(["--particles", bcsv, "--params", bp, "--mode", "throughput", "--steps",
                  str(steps), "--workdir", os.path.join(d, "lig")], a.procs)
        # LIGGGHTS on one process as well: on a loaded machine it can beat its 2-rank run,
        # and the ratio is taken against the faster of the two (the stronger peer).
        l1 = lig(["--particles", bcsv, "--params", bp, "--mode", "throughput", "--steps",
                  str(steps), "--workdir", os.path.join(d, "lig1")], 1)
        ro.append(o["particle_steps_per_s"])
        cpu_o.append(o["particle_steps_per_cpu_s"])
        rl.append(l_["particle_steps_per_s"])
        rl1.append(l1["particle_steps_per_s"])
        cpu_l.append(l_["particle_steps_per_cpu_s"])
        ratio.append(ro[-1] / max(rl[-1], rl1[-1]))
        print(f"  {label} run {k + 1}: snowdrift {ro[-1]:.3e} ({cpu_o[-1]:.3e}/CPU-s), "
              f"liggghts {l_['procs']} procs {rl[-1]:.3e} (cpu share {l_['cpu_share']:.2f}), "
              f"1 proc {rl1[-1]:.3e}; ratio {ratio[-1]:.2f}", flush=True)
    return dict(n=n_act, steps=steps, ours=ro, lig=rl, lig1=rl1, ratio=ratio,
                cpu_ours=cpu_o, cpu_lig=cpu_l, last_ours=o, last_lig=l_)


def solid_fraction(csv_path, prm):
    import numpy as np

    a = np.genfromtxt(csv_path, delimiter=",", names=True)
    f = bedstats.bed_figures(a["x"], a["z"], a["radius"], prm["span_m"], prm["boxes"], prm["ground_z"])
    return f.get("solid_fraction"), f.get("solid_fraction_core")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--work", default="out/bench-dem")
    ap.add_argument("--procs", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--base-n", type=int, default=2000)
    ap.add_argument("--base-roof-m", type=float, default=0.3)
    ap.add_argument("--settle-max-steps", type=int, default=60_000)
    ap.add_argument("--settle-procs", type=int, default=0, help="LIGGGHTS procs for settling (default --procs)")
    ap.add_argument("--reuse-settled", action="store_true")
    ap.add_argument("--steps-20k", type=int, default=500)
    ap.add_argument("--steps-case1", type=int, default=100)
    ap.add_argument("--deep-grains", type=int, default=20_000, help="grains of the deep bed")
    ap.add_argument("--deep-depth-m", type=float, default=0.1, help="settled depth aimed at")
    ap.add_argument("--deep-settle-steps", type=int, default=100_000,
                    help="most LIGGGHTS steps for pouring and settling the deep bed")
    ap.add_argument("--steps-deep", type=int, default=2000)
    a = ap.parse_args()
    w = os.path.abspath(a.work)
    os.makedirs(w, exist_ok=True)
    loose = os.path.join(w, "loose")

    # 1. Loose lattice of Case 1's depth, settled without cohesion by both.
    n_base = a.base_n
    subprocess.run([sys.executable, os.path.join(PEER, "make_bed.py"), "--n", str(n_base),
                    "--roof-length", str(a.base_roof_m), "--out-dir", loose], check=True,
                   capture_output=True)
    prm_path = os.path.join(loose, "params.json")
    with open(prm_path) as f:
        prm = json.load(f)
    pcsv = os.path.join(loose, "particles.csv")
    s_ours_csv = os.path.join(w, "settled_snowdrift.csv")
    print(f"settling {n_base} grains (no cohesion, dt {prm['dt_s']:.3e} s) in both engines ...", flush=True)
    cache = os.path.join(w, "settle.json")
    if a.reuse_settled and os.path.exists(cache):
        s_ours, s_lig = json.load(open(cache))
        print("  (settled beds reused from an earlier run: --reuse-settled)")
    else:
        s_ours = ours(["settle", "--particles", pcsv, "--params", prm_path,
                       "--steps", str(a.settle_max_steps), "--out", s_ours_csv], 2)
        s_lig = lig(["--particles", pcsv, "--params", prm_path, "--mode", "settle",
                     "--steps", str(a.settle_max_steps), "--workdir", os.path.join(w, "lig_settle")],
                    a.settle_procs or a.procs)
        json.dump([s_ours, s_lig], open(cache, "w"))
    phi_o, phic_o = solid_fraction(s_ours_csv, prm)
    phi_l, phic_l = solid_fraction(s_lig["settled_csv"], prm)
    print(f"  snowdrift: {s_ours['steps']} steps, settled {s_ours['settled']}, "
          f"{s_ours['wall_s']:.1f} s wall; solid fraction {phi_o:.4f} (core {phic_o:.4f})")
    print(f"  liggghts : {s_lig['steps']} steps, settled {s_lig['settled']}, "
          f"{s_lig['wall_s']:.1f} s loop; solid fraction {phi_l:.4f} (core {phic_l:.4f})")

    # 2. Tiled beds, with cohesion, alternating runs.
    res = {}
    for label, n, steps in (("20k", 20_000, a.steps_20k), ("case1", CASE1_N, a.steps_case1)):
        d = os.path.join(w, f"bed_{label}")
        n_on = sum(1 for _ in open(s_ours_csv)) - 1
        copies = math.ceil(n / (0.9 * n_on)) + 1
        subprocess.run([sys.executable, os.path.join(PEER, "tile_bed.py"), "--particles", s_ours_csv,
                        "--params", prm_path, "--copies", str(copies), "--max-n", str(n),
                        "--out-dir", d], check=True, capture_output=True, cwd=PEER)
        bp = os.path.join(d, "params.json")
        with open(bp) as f:
            bprm = json.load(f)
        bprm["cohesion"] = True
        with open(bp, "w") as f:
            json.dump(bprm, f, indent=1)
        bcsv = os.path.join(d, "particles.csv")
        sx0, sx1, _zb = bedstats.support_surface(
            __import__("numpy").genfromtxt(pcsv, delimiter=",", names=True)["x"], prm["boxes"],
            prm["ground_z"])
        dropped = drop_seam_overlaps(bcsv, sx0, sx1 - sx0, prm["span_m"])
        n_act = sum(1 for _ in open(bcsv)) - 1
        print(f"  {label}: {n_act} grains ({dropped} dropped at the tile joints)", flush=True)
        res[label] = alternate(label, bcsv, bp, d, steps, n_act, a)

    # 3. The deep bed: poured and settled without cohesion by LIGGGHTS alone, walls as its
    # primitives; cached under --work (keyed by its inputs), so a rerun does not settle again.
    dd = os.path.join(w, f"deep_{a.deep_grains}")
    key = dict(n=a.deep_grains, depth_m=a.deep_depth_m, settle_max_steps=a.deep_settle_steps)
    cache = os.path.join(dd, "settle.json")
    s_deep = None
    if os.path.exists(cache):
        c = json.load(open(cache))
        if c.get("key") == key and os.path.exists(c["lig"]["settled_csv"]):
            s_deep, deep_made = c["lig"], c["made"]
    dprm_path = os.path.join(dd, "loose", "params.json")
    print(f"deep bed: LIGGGHTS pours and settles {a.deep_grains} grains (no cohesion, primitive floor "
          f"and side walls) ...", flush=True)
    if s_deep is None:
        deep_made = run_json([sys.executable, os.path.join(PEER, "deep_bed.py"), "--n", str(a.deep_grains),
                              "--depth", str(a.deep_depth_m), "--out-dir", os.path.join(dd, "loose")])
        s_deep = lig(["--particles", os.path.join(dd, "loose", "particles.csv"), "--params", dprm_path,
                      "--mode", "settle", "--steps", str(a.deep_settle_steps),
                      "--workdir", os.path.join(dd, "lig_settle")], a.settle_procs or a.procs)
        with open(cache, "w") as f:
            json.dump(dict(key=key, made=deep_made, lig=s_deep), f, indent=1)
    else:
        print(f"  (settled deep bed reused from {cache})")
    with open(dprm_path) as f:
        dprm = json.load(f)
    # The start file of both engines: the settled positions, no velocities (both start at rest).
    import numpy as np

    st = np.genfromtxt(s_deep["settled_csv"], delimiter=",", names=True)
    bdir = os.path.join(dd, "bed")
    os.makedirs(bdir, exist_ok=True)
    dcsv = os.path.join(bdir, "particles.csv")
    write_bed(dcsv, st["x"], st["y"], st["z"], st["radius"])
    dprm["cohesion"] = True
    dbp = os.path.join(bdir, "params.json")
    with open(dbp, "w") as f:
        json.dump(dprm, f, indent=1)
    n_deep = len(st)
    pairs, wallc = deep_bed.count_contacts(st["x"], st["y"], st["z"], st["radius"], dprm["span_m"],
                                           dprm["primitive_walls"])
    fig = bedstats.bed_figures(st["x"], st["z"], st["radius"], dprm["span_m"], dprm["boxes"], dprm["ground_z"])
    z_deep = (2 * pairs + wallc) / n_deep
    print(f"  liggghts: {s_deep['steps']} steps (dt {dprm['dt_s']:.3e} s), settled {s_deep['settled']}, "
          f"{s_deep['wall_s']:.1f} s loop on {s_deep['procs']} procs; "
          f"box {deep_made['box_length_m']:.4f} m x {dprm['span_m']} m, "
          f"depth {fig.get('bed_height_m', float('nan')):.4f} m, solid fraction {fig.get('solid_fraction'):.4f} "
          f"(core {fig.get('solid_fraction_core') or float('nan'):.4f}), {n_deep} grains "
          f"({s_deep['n_lost']} lost), {z_deep:.2f} contacts per grain "
          f"((2 x {pairs} pairs + {wallc} on walls) / {n_deep})", flush=True)
    res["deep"] = alternate("deep", dcsv, dbp, bdir, a.steps_deep, n_deep, a)

    print()
    print(f"DEM throughput, particle-steps/s, median of {a.repeats} "
          f"(snowdrift {2} threads, LIGGGHTS {s_lig['procs']} procs, dt {prm['dt_s']:.3e} s):")
    for label, r in res.items():
        print(f"  {label:5s} N={r['n']:6d} x {r['steps']} steps: snowdrift {statistics.median(r['ours']):.3e} "
              f"(per CPU-s {statistics.median(r['cpu_ours']):.3e}, contacts {r['last_ours']['contacts']} "
              f"at the end, {2 * r['last_ours']['contacts'] / r['n']:.2f} per grain without walls), "
              f"liggghts {statistics.median(r['lig']):.3e} on {a.procs} procs (per CPU-s incl. start-up "
              f"{statistics.median(r['cpu_lig']):.3e}), {statistics.median(r['lig1']):.3e} on 1; "
              f"ratio {statistics.median(r['ratio']):.2f}")
    print(f"settled solid fraction (no cohesion, bedstats.py): snowdrift {phi_o:.4f}, liggghts {phi_l:.4f}, "
          f"difference {abs(phi_o - phi_l):.4f}; core {phic_o:.4f} vs {phic_l:.4f}")
    print(f"deep bed (settled by LIGGGHTS, primitive walls, dt {dprm['dt_s']:.3e} s): depth "
          f"{fig.get('bed_height_m', float('nan')):.4f} m, solid fraction {fig.get('solid_fraction'):.4f}, "
          f"{z_deep:.2f} contacts per grain at the start ((2 x {pairs} pairs + {wallc} on walls) / {n_deep}); "
          f"ratio {statistics.median(res['deep']['ratio']):.2f}")
    allr = [x for r in res.values() for x in r["ratio"]]
    print(f"ratio snowdrift/liggghts: {statistics.median(allr):.2f}")


if __name__ == "__main__":
    main()
