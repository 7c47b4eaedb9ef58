"""Generate a test bed for run.py: a loose jittered lattice of snow particles
above one roof block, plus the matching params JSON (Table 1 of Zhao et al. 2016,
materials of docs/design.md §3).

    python3 make_bed.py --n 2000 --roof-length 0.2 --out-dir DIR [--cohesion] [--dt-fraction 0.075]

Writes DIR/particles.csv (id,x,y,z,radius in m) and DIR/params.json.
Diameters d ~ N(3 mm, 0.05 mm) truncated at 3 sigma (Table 3); lattice pitch
1.2 d_max in x and z, span/ny >= 1.1 d_max in y, with a +-0.05 d jitter, so no pair overlaps at the start.
"""

from __future__ import annotations

import argparse
import json
import math
import os

import numpy as np

D_MEAN_M = 3.0e-3
D_SD_M = 0.05e-3
RHO_P = 30.0
E_P = 2.858e5  # Eq. (24) at rho = 30 kg/m^3, theta = -10 C
NU_P = 0.25


def rayleigh_step_s(r_min_m, rho, e_pa, nu):
    """T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766) (EDEM/LIGGGHTS form, docs/design.md §3)."""
    g = e_pa / (2.0 * (1.0 + nu))
    return math.pi * r_min_m * math.sqrt(rho / g) / (0.1631 * nu + 0.8766)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--roof-length", type=float, default=0.2, help="m")
    ap.add_argument("--roof-height", type=float, default=0.9, help="m (H of docs/design.md §3)")
    ap.add_argument("--span", type=float, default=0.011, help="m")
    ap.add_argument("--cohesion", action="store_true")
    ap.add_argument("--dt-fraction", type=float, default=0.075, help="dt / T_R")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out-dir", required=True)
    a = ap.parse_args()

    rng = np.random.default_rng(a.seed)
    d = rng.normal(D_MEAN_M, D_SD_M, size=4 * a.n)
    d = d[np.abs(d - D_MEAN_M) <= 3 * D_SD_M][: a.n]
    pitch = 1.2 * (D_MEAN_M + 3 * D_SD_M)
    nx = int(a.roof_length / pitch)
    # rows across the span: pitch >= 1.1 d_max there (periodic, so span/ny exactly)
    ny = max(1, int(a.span / (1.1 * (D_MEAN_M + 3 * D_SD_M))))
    nz = math.ceil(a.n / (nx * ny))
    idx = np.arange(a.n)
    ix, iy, iz = idx % nx, (idx // nx) % ny, idx // (nx * ny)
    jit = lambda: rng.uniform(-0.05, 0.05, a.n) * D_MEAN_M  # noqa: E731
    x = (ix + 0.5) * (a.roof_length / nx) + jit()
    y = (iy + 0.5) * (a.span / ny) + jit()
    z = a.roof_height + (iz + 0.5) * pitch + jit()
    os.makedirs(a.out_dir, exist_ok=True)
    with open(os.path.join(a.out_dir, "particles.csv"), "w") as f:
        f.write("id,x,y,z,radius\n")
        for i in range(a.n):
            f.write(f"{i},{x[i]:.9g},{y[i]:.9g},{z[i]:.9g},{d[i] / 2:.9g}\n")

    t_r = rayleigh_step_s(d.min() / 2, RHO_P, E_P, NU_P)
    top = a.roof_height + (nz + 1) * pitch
    params = {
        "span_m": a.span,
        "domain": [-0.1 * a.roof_length - 0.02, 1.1 * a.roof_length + 0.02, 0.0, top + 0.01],
        "boxes": [[0.0, a.roof_length, 0.0, a.roof_height]],
        "ground_z": 0.0,
        "dt_s": a.dt_fraction * t_r,
        "gravity": 9.81,
        "particle": {"density": RHO_P, "E": E_P, "nu": NU_P},
        "wall": {"E": 3e10, "nu": 0.2},
        "pp": {"e": 0.01, "mu_s": 0.2, "mu_r": 0.05, "K": 11000},
        "pw": {"e": 0.01, "mu_s": 0.3, "mu_r": 0.1, "K": 11000},
        "cohesion": bool(a.cohesion),
        "neighbor_skin_m": 0.0006,
        "settle_ke_per_particle_J": 2.0e-13,
        "settle_check_every": 2000,
    }
    with open(os.path.join(a.out_dir, "params.json"), "w") as f:
        json.dump(params, f, indent=1)
    print(json.dumps({"n": a.n, "nx": nx, "ny": ny, "nz": nz, "T_R_s": t_r, "dt_s": params["dt_s"]}))


if __name__ == "__main__":
    main()
