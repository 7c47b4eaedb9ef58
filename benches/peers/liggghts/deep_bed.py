"""The deep bed of `make bench-dem` (issue 27): a walled box for LIGGGHTS to pour and settle.

    python3 deep_bed.py --n 20000 --depth 0.1 --out-dir DIR [--seed 1]

Writes DIR/particles.csv, a loose jittered lattice of `n` grains (make_bed.py: the same
diameters, N(3 mm, 0.05 mm) truncated at 3 sigma, the same material, dt = 0.075 T_R) over a
flat floor z = 0 between two side walls x = 0 and x = L, periodic in y over the other beds'
span (0.011 m), and DIR/params.json. L is chosen so that the bed settles to about `depth`
(solid fraction PHI_GUESS assumed); the lattice, about twice as tall, falls into the box
under gravity: the pour.  The walls are given twice in params.json, for the two engines:

  primitive_walls  [["zplane", 0], ["xplane", 0], ["xplane", L]]: LIGGGHTS's primitive
                   planes (run.py), as its users set up a flat roof;
  ground_z, boxes  the floor z = 0 and two blocks [-t, 0] and [L, L + t] reaching the
                   domain's top, whose inner faces are those planes (snowdrift has no
                   x-plane wall; dem_peer.rs builds a ground plane and a BoxXZ per box).

Both are of the wall material of the other beds (E 3e10 Pa, not the snow's: a softer wall
lets cohesion press grains into it past the overlap detector's 0.1 r).  `count_contacts`
gives the contacts per grain of a bed file (geometric overlaps, used by bench_dem.py).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
PHI_GUESS = 0.57  # solid fraction of the settled bed assumed for the box length
WALL_T_M = 0.01  # thickness of snowdrift's side-wall blocks


def count_contacts(x, y, z, r, span_m, primitive_walls):
    """(particle pairs overlapping, grain-wall overlaps) of a bed, y periodic over span_m;
    the walls are primitive_walls' planes."""
    x, y, z, r = (np.asarray(v, float) for v in (x, y, z, r))
    o = np.argsort(x, kind="stable")
    xs, ys, zs, rs = x[o], y[o], z[o], r[o]
    reach = 2.0 * float(rs.max()) if len(rs) else 0.0
    pairs = 0
    for k in range(1, len(xs)):
        dx = xs[k:] - xs[:-k]
        if dx.min() > reach:  # sorted in x: no pair further apart in order can touch
            break
        dy = ys[k:] - ys[:-k]
        dy -= span_m * np.round(dy / span_m)
        dz = zs[k:] - zs[:-k]
        pairs += int(np.count_nonzero(dx * dx + dy * dy + dz * dz < (rs[k:] + rs[:-k]) ** 2))
    axis = {"xplane": x, "yplane": y, "zplane": z}
    walls = sum(int(np.count_nonzero(np.abs(axis[kind] - float(pos)) < r)) for kind, pos in primitive_walls)
    return pairs, walls


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=20_000)
    ap.add_argument("--depth", type=float, default=0.1, help="m, settled depth aimed at")
    ap.add_argument("--span", type=float, default=0.011, help="m (the other beds' span)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out-dir", required=True)
    a = ap.parse_args()

    # mean grain volume of N(3 mm, 0.05 mm): pi/6 E[d^3] = pi/6 (mu^3 + 3 mu sigma^2)
    mu, sd = 3.0e-3, 0.05e-3
    v_grain = math.pi / 6.0 * (mu**3 + 3.0 * mu * sd * sd)
    length = a.n * v_grain / (PHI_GUESS * a.span * a.depth)
    r = subprocess.run([sys.executable, os.path.join(HERE, "make_bed.py"), "--n", str(a.n),
                        "--roof-length", f"{length:.9g}", "--roof-height", "0", "--span", str(a.span),
                        "--seed", str(a.seed), "--out-dir", a.out_dir],
                       capture_output=True, text=True, check=True)
    lattice = json.loads(r.stdout.strip().splitlines()[-1])
    prm_path = os.path.join(a.out_dir, "params.json")
    with open(prm_path) as f:
        prm = json.load(f)
    top = prm["domain"][3]
    prm["domain"] = [-WALL_T_M - 0.002, length + WALL_T_M + 0.002, 0.0, top]
    prm["ground_z"] = 0.0
    prm["boxes"] = [[-WALL_T_M, 0.0, 0.0, top], [length, length + WALL_T_M, 0.0, top]]
    prm["primitive_walls"] = [["zplane", 0.0], ["xplane", 0.0], ["xplane", length]]
    prm["cohesion"] = False
    with open(prm_path, "w") as f:
        json.dump(prm, f, indent=1)
    print(json.dumps({"n": a.n, "box_length_m": length, "lattice_top_m": top, "dt_s": prm["dt_s"],
                      "nx": lattice["nx"], "ny": lattice["ny"], "nz": lattice["nz"]}))


if __name__ == "__main__":
    main()
