#!/usr/bin/env python3
"""How much of a coupled run's snow bed is at rest, and why not: grain speed and air speed by
height over the middle of the lower roof, read from one checkpoint of `snowdrift-couple`.

    python3 benches/bed_motion.py CHECKPOINT.h5 [--x0 8.0 --x1 8.9] [--z-floor 0.9] [--bin 0.01]

Prints, per `bin` metres of height above `z-floor` for the grains with x0 < x < x1: their number,
median speed and median x and z velocity; then the share of grains and of contact pairs slower
than 1e-4, 1e-3 and 1e-2 m/s (translation and rim speed of rotation), which bounds what a rule
that skips grains at rest could save (issue 27); then, for the air column at the middle of the
stretch, each cell's fluid fraction, x velocity, drag coefficient beta of the coupling,
turbulent kinetic energy k and eddy viscosity nu_t.
"""
from __future__ import annotations

import argparse

import h5py
import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("checkpoint")
    ap.add_argument("--x0", type=float, default=8.0)
    ap.add_argument("--x1", type=float, default=8.9)
    ap.add_argument("--z-floor", type=float, default=0.9, help="the lower roof's surface [m]")
    ap.add_argument("--bin", type=float, default=0.01)
    a = ap.parse_args()
    f = h5py.File(a.checkpoint, "r")
    t = float(f["clock"].attrs["time_s"])
    x = f["particles/position"][:]
    v = f["particles/velocity"][:]
    w = f["particles/angular_velocity"][:]
    r = f["particles/radius"][:]
    ids = f["particles/id"][:]
    speed = np.linalg.norm(v, axis=1)
    rim = np.linalg.norm(w, axis=1) * r
    print(f"{a.checkpoint}: t = {t:.4f} s, {len(ids)} grains")
    on = (x[:, 0] > a.x0) & (x[:, 0] < a.x1) & (x[:, 2] > a.z_floor)
    z = x[on, 2] - a.z_floor
    print(f"\ngrains over x {a.x0}-{a.x1} m by height above {a.z_floor} m ({on.sum()} grains)")
    print("height (m) | grains | median |v| (m/s) | median v_x | median v_z")
    for lo in np.arange(0.0, z.max() + a.bin, a.bin):
        m = (z >= lo) & (z < lo + a.bin)
        if m.sum():
            s, vx, vz = speed[on][m], v[on, 0][m], v[on, 2][m]
            print(f"{lo:.3f}-{lo + a.bin:.3f} | {m.sum()} | {np.median(s):.4f} | "
                  f"{np.median(vx):+.4f} | {np.median(vz):+.4f}")
    index = {int(i): k for k, i in enumerate(ids)}
    pi = np.array([index[int(i)] for i in f["contacts/pair_id_i"][:]], dtype=np.int64)
    pj = np.array([index[int(j)] for j in f["contacts/pair_id_j"][:]], dtype=np.int64)
    print("\nat rest below a speed (translation and rim speed of rotation), whole domain:")
    print("speed (m/s) | grains | contact pairs with both at rest")
    for th in (1e-4, 1e-3, 1e-2):
        slow = (speed < th) & (rim < th)
        both = slow[pi] & slow[pj] if len(pi) else np.array([])
        print(f"{th:g} | {slow.mean():.3f} | {both.mean() if len(pi) else float('nan'):.3f}")
    xf, zf = f["mesh/xf"][:], f["mesh/zf"][:]
    nx, nz = len(xf) - 1, len(zf) - 1
    u = f["fluid/u"][:].reshape(nz, nx + 1)
    alpha = f["fluid/alpha_f"][:].reshape(nz, nx)
    beta = f["fluid/source_u_beta"][:].reshape(nz, nx + 1)
    kk = f["fluid/k"][:].reshape(nz, nx)
    nut = f["fluid/nu_t"][:].reshape(nz, nx)
    solid = f["mesh/solid"][:]
    i = int(np.searchsorted(xf, 0.5 * (a.x0 + a.x1))) - 1
    print(f"\nair at the x-face {xf[i]:.4f} m (cells above the roof)")
    print("z (m) | alpha_f | u (m/s) | beta (kg/m^3/s) | k (m^2/s^2) | nu_t (m^2/s)")
    for k in range(nz):
        zc = 0.5 * (zf[k] + zf[k + 1])
        if solid[k, i] == 0 and a.z_floor < zc < a.z_floor + max(0.3, z.max() + 0.1):
            print(f"{zc:.4f} | {alpha[k, i]:.3f} | {u[k, i]:+.3f} | {beta[k, i]:.3e} | "
                  f"{kk[k, i]:.3e} | {nut[k, i]:.3e}")


if __name__ == "__main__":
    main()
