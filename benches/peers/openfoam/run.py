#!/usr/bin/env python3
"""Run OpenFOAM v1912 simpleFoam on a snowdrift mesh (same cells) and print one
JSON line with the stepped-roof flow figures.

    python3 run.py --mesh mesh.h5 --params params.json --workdir DIR

mesh.h5 (snowdrift schema): /mesh/xf (nx+1), /mesh/zf (nz+1) face coordinates [m],
/mesh/solid (nz, nx) u8 with 1 = building, attribute /mesh span_m.
params.json: {"v_b": 24, "z_b": 10, "alpha": 0.16, "rho": 1.225, "mu": 1.79e-5,
"turbulence": "realizableKE" | "kEpsilon" | any OpenFOAM RASModel name,
"iterations": N}; optional "residual_tol" (default 1e-5: all initial residuals
below it stop the run), "H_m" and "x_windward_m" (default: read from the mask:
the first building column's left face and its height).

The case (DIR/case): constant/polyMesh written directly from the grid, solid cells
removed, one cell thick in y (frontAndBack empty); patches inlet, outlet,
ground (wall), top (symmetry), building (wall); Table 2 inlet profiles per inlet
face centre; outlet zeroGradient with p = 0; walls noSlip + nutkWallFunction,
kqRWallFunction, epsilonWallFunction; SIMPLEC, linearUpwind for U, limitedLinear
for k and epsilon.  checkMesh must pass (else exit 3).

Post-processing on the cell-centre field (bilinear between fluid cell centres):
  line.csv: u along z = H + 0.05 H over x/H = 0..3 (x from the lower roof's
      windward edge, H = lower roof height);
  profiles.csv: u(z) at x/H = 0.5, 1, 1.5, 2, 2.5, 3 from the roof to z = 3 H.
With "monitor": true in params.json the case also writes, every iteration, the force
on the building (postProcessing/forces) and U at 61 probes on the line
(postProcessing/roofLine), for the steady criterion of benches/bench_cfd.py.
  U0 = inlet u at z = H.
Figures: leading-edge separation (a stretch of u < 0 on the line starting at
x/H <= 0.5), its start and reattachment x/H (the sign change - to + ending that
stretch; null if separated and not reattached on the line, or not separated),
the largest change of u/U0 on the line since the previous write (convergence),
step vortex (min u/U0 on the line over x/H = 2.5..3),
min and mean u/U0 over x/H = 1..2.5.
Exit 0 ok, 2 bad input, 3 OpenFOAM failed.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import case as casemod  # noqa: E402
from polymesh import StructuredMesh  # noqa: E402

PROFILE_XH = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0]


def fail(code, msg):
    print(json.dumps({"error": msg}))
    sys.exit(code)


def foam_env():
    env = dict(os.environ)
    # The Debian package's bashrc does not source cleanly; its binaries only need
    # to find etc/controlDict under WM_PROJECT_DIR.
    env.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
    env.setdefault("WM_PROJECT_VERSION", "v1912")
    return env


def run_tool(args, cwd, log_name, env):
    t0 = time.perf_counter()
    with open(os.path.join(cwd, log_name), "w") as log:
        res = subprocess.run(args, cwd=cwd, stdout=log, stderr=subprocess.STDOUT, env=env)
    dt = time.perf_counter() - t0
    with open(os.path.join(cwd, log_name)) as f:
        text = f.read()
    return res.returncode, text, dt


def read_mesh(path):
    with h5py.File(path, "r") as f:
        if "mesh" not in f:
            fail(2, f"{path}: no /mesh group")
        g = f["mesh"]
        for k in ("xf", "zf", "solid"):
            if k not in g:
                fail(2, f"{path}: missing /mesh/{k}")
        span = g.attrs.get("span_m")
        if span is None:
            fail(2, f"{path}: missing attribute /mesh span_m")
        return g["xf"][()], g["zf"][()], g["solid"][()], float(span)


def roof_geometry(xf, zf, solid):
    """Windward edge x, lower roof height H, step x and higher roof height from the mask."""
    cols = np.where(solid.any(axis=0))[0]
    if len(cols) == 0:
        fail(2, "mesh has no building cells")
    height = np.zeros(solid.shape[1])
    for i in cols:
        height[i] = zf[np.where(solid[:, i])[0].max() + 1]
    i0 = cols[0]
    h = height[i0]
    higher = [i for i in cols if height[i] > h + 1e-9]
    x_step = xf[higher[0]] if higher else None
    return xf[i0], h, x_step, (height[higher[0]] if higher else None)


def read_internal(path, vector):
    with open(path) as f:
        text = f.read()
    m = re.search(r"internalField\s+nonuniform\s+List<\w+>\s*(\d+)\s*\(", text)
    if not m:
        u = re.search(r"internalField\s+uniform\s+(\([^)]*\)|\S+);", text)
        raise ValueError(f"{path}: internalField not nonuniform ({u.group(1) if u else '?'})")
    n = int(m.group(1))
    body = text[m.end() :]
    body = body[: body.find("\n)")]  # the list closes with ")" on its own line
    if vector:
        vals = re.findall(r"\(([^()]*)\)", body)
        a = np.array([[float(v) for v in s.split()] for s in vals])
    else:
        a = np.array([float(v) for v in body.split()])
    if len(a) != n:
        raise ValueError(f"{path}: {len(a)} values, header says {n}")
    return a


class CellField:
    """Bilinear interpolation between fluid cell centres of the structured grid."""

    def __init__(self, mesh, values):
        self.m = mesh
        full = np.full((mesh.nz, mesh.nx) + values.shape[1:], np.nan)
        full[~mesh.solid] = values
        self.full = full

    def __call__(self, x, z):
        m = self.m
        i = int(np.clip(np.searchsorted(m.xc, x) - 1, 0, m.nx - 2))
        k = int(np.clip(np.searchsorted(m.zc, z) - 1, 0, m.nz - 2))
        tx = np.clip((x - m.xc[i]) / (m.xc[i + 1] - m.xc[i]), 0, 1)
        tz = np.clip((z - m.zc[k]) / (m.zc[k + 1] - m.zc[k]), 0, 1)
        w = np.array([(1 - tx) * (1 - tz), tx * (1 - tz), (1 - tx) * tz, tx * tz])
        v = np.array([self.full[k, i], self.full[k, i + 1], self.full[k + 1, i], self.full[k + 1, i + 1]])
        ok = ~np.isnan(v.reshape(4, -1)[:, 0])
        if not ok.any():
            return np.full(v.shape[1:], np.nan)
        # next to a wall one corner is solid: renormalise over the fluid corners
        w = w * ok
        return np.tensordot(w / w.sum(), np.nan_to_num(v), axes=1)


def residuals(log):
    last = {}
    for name, val in re.findall(r"Solving for (\w+), Initial residual = ([0-9.eE+-]+)", log):
        last[name] = float(val)
    its = re.findall(r"^Time = (\d+)\s*$", log, flags=re.M)
    conv = re.search(r"SIMPLE solution converged in (\d+) iterations", log)
    return last, (int(its[-1]) if its else 0), (int(conv.group(1)) if conv else None)


def run_case(case, mesh, prm, env):
    """Write the case, run checkMesh (must pass) and simpleFoam; (seconds, ok, log)."""
    if os.path.exists(case):
        shutil.rmtree(case)
    os.makedirs(case)
    mesh.write(case)
    casemod.write_fields(case, mesh, prm)
    casemod.write_constant(case, prm)
    casemod.write_system(case, prm)
    rc, cm_log, _ = run_tool(["checkMesh"], case, "log.checkMesh", env)
    mesh_ok = rc == 0 and "Mesh OK." in cm_log
    if not mesh_ok:
        failed = [l.strip() for l in cm_log.splitlines() if "***" in l or "FATAL" in l]
        fail(3, f"checkMesh failed: {failed[:5]} (see {case}/log.checkMesh)")
    rc, sf_log, sf_s = run_tool(["simpleFoam"], case, "log.simpleFoam", env)
    if "Unknown RASModel type" in sf_log:
        m = re.search(r"Valid RASModel types :\s*\d+\s*\(([^)]*)\)", sf_log)
        fail(2, f"unknown RASModel {prm['turbulence']!r}; OpenFOAM v1912 offers: {m.group(1).split() if m else '?'}")
    if rc != 0:
        tail = [l for l in sf_log.splitlines() if l.strip()][-12:]
        fail(3, f"simpleFoam exit {rc}: {' | '.join(tail)}")
    return sf_s, mesh_ok, sf_log


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mesh", required=True)
    ap.add_argument("--params", required=True)
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--post-only", action="store_true", help="re-sample an existing DIR/case without running")
    a = ap.parse_args()
    with open(a.params) as f:
        prm = json.load(f)
    for key in ("v_b", "z_b", "alpha", "rho", "mu", "turbulence", "iterations"):
        if key not in prm:
            fail(2, f"{a.params}: missing key {key!r}")
    for tool in ("simpleFoam", "checkMesh"):
        if shutil.which(tool) is None:
            fail(2, f"{tool} not on PATH (Debian package openfoam)")
    xf, zf, solid, span = read_mesh(a.mesh)
    mesh = StructuredMesh(xf, zf, solid, span)
    x_w, h, x_step, h2 = roof_geometry(mesh.xf, mesh.zf, mesh.solid)
    x_w = float(prm.get("x_windward_m", x_w))
    h = float(prm.get("H_m", h))

    if prm.get("monitor"):
        prm["monitor"] = {
            "x_windward_m": x_w,
            "H_m": h,
            "x_step_m": x_step if x_step is not None else x_w + 3.0 * h,
            "y_m": 0.5 * span,
        }
    case = os.path.join(a.workdir, "case")
    env = foam_env()
    if a.post_only:
        if not os.path.isdir(case):
            fail(2, f"--post-only: no case at {case}")
        cm_log = open(os.path.join(case, "log.checkMesh")).read()
        sf_log = open(os.path.join(case, "log.simpleFoam")).read()
        mesh_ok = "Mesh OK." in cm_log
        m = re.findall(r"ExecutionTime = ([0-9.]+) s\s+ClockTime = ([0-9.]+) s", sf_log)
        sf_s = float(m[-1][1]) if m else None
    else:
        sf_s, mesh_ok, sf_log = run_case(case, mesh, prm, env)
    res, iters, conv_at = residuals(sf_log)
    times = [d for d in os.listdir(case) if re.fullmatch(r"\d+(\.\d+)?", d) and d != "0"]
    if not times:
        fail(3, "simpleFoam wrote no time directory")
    last = max(times, key=float)
    U = read_internal(os.path.join(case, last, "U"), vector=True)
    k = read_internal(os.path.join(case, last, "k"), vector=False)
    if U.shape[0] != mesh.n_cells or not np.isfinite(U).all():
        fail(3, f"U at time {last}: {U.shape[0]} values for {mesh.n_cells} cells or non-finite")
    fu = CellField(mesh, U)
    fk = CellField(mesh, k)
    u0 = float(casemod.inlet_profiles(np.array([h]), prm["v_b"], prm["z_b"], prm["alpha"])[0][0])

    # horizontal line 0.05 H above the lower roof
    xh = np.linspace(0.0, 3.0, 601)
    z_line = h + 0.05 * h
    line = np.array([fu(x_w + s * h, z_line) for s in xh])
    kl = np.array([fk(x_w + s * h, z_line) for s in xh])
    ur = line[:, 0] / u0
    with open(os.path.join(a.workdir, "line.csv"), "w") as f:
        f.write("x_over_H,x_m,z_m,u_m_s,w_m_s,u_over_U0,k_m2_s2\n")
        for s, v, kk, r in zip(xh, line, kl, ur):
            f.write(f"{s:.4f},{x_w + s * h:.6f},{z_line:.6f},{v[0]:.6g},{v[2]:.6g},{r:.6g},{kk:.6g}\n")
    with open(os.path.join(a.workdir, "profiles.csv"), "w") as f:
        f.write("x_over_H,z_over_H,z_m,u_m_s,w_m_s,u_over_U0\n")
        prof_min = {}
        for s in PROFILE_XH:
            zs = np.linspace(h, 3.0 * h, 201)[1:]
            vals = np.array([fu(x_w + s * h, z) for z in zs])
            prof_min[str(s)] = float(np.nanmin(vals[:, 0]) / u0)
            for z, v in zip(zs, vals):
                f.write(f"{s},{z / h:.5f},{z:.6f},{v[0]:.6g},{v[2]:.6g},{v[0] / u0:.6g}\n")

    # leading-edge bubble: the first stretch of u < 0 on the line that starts before x/H = 0.5
    neg = ur < 0
    start = next((j for j in range(len(ur)) if neg[j] and xh[j] <= 0.5), None)
    separated = start is not None
    bubble_start = bubble_end = reattach = None
    if separated:
        bubble_start = float(xh[start])
        end = next((j for j in range(start, len(ur)) if not neg[j]), None)
        if end is not None:
            # linear interpolation of the zero crossing
            reattach = float(xh[end - 1] + (xh[end] - xh[end - 1]) * (-ur[end - 1]) / (ur[end] - ur[end - 1]))
            bubble_end = reattach
    # convergence of the figures: the line at the previous write
    prev_change = None
    earlier = sorted((t for t in times if t != last), key=float)
    if earlier:
        try:
            fu_prev = CellField(mesh, read_internal(os.path.join(case, earlier[-1], "U"), vector=True))
            ur_prev = np.array([fu_prev(x_w + s * h, z_line)[0] for s in xh]) / u0
            prev_change = {"vs_iteration": int(float(earlier[-1])), "max_abs_delta_u_over_U0": float(np.abs(ur - ur_prev).max())}
        except ValueError:
            pass
    mid = (xh >= 1.0) & (xh <= 2.5)
    step = (xh >= 2.5) & (xh <= 3.0)
    out = {
        "peer": "openfoam",
        "openfoam_version": "v1912",
        "turbulence": prm["turbulence"],
        "cells": mesh.n_cells,
        "grid": [mesh.nx, mesh.nz],
        "checkMesh_ok": mesh_ok,
        "iterations": iters,
        "converged_at": conv_at,
        "final_initial_residuals": res,
        "simpleFoam_s": sf_s,
        "H_m": h,
        "x_windward_m": x_w,
        "x_step_m": x_step,
        "higher_roof_m": h2,
        "U0_m_s": u0,
        "z_line_m": z_line,
        "leading_edge_separation": separated,
        "u_over_U0_at_xH_0.1": float(np.interp(0.1, xh, ur)),
        "bubble_start_x_over_H": bubble_start,
        "reattachment_x_over_H": reattach,
        "line_change_since_previous_write": prev_change,
        "min_u_over_U0_xH_1_2.5": float(ur[mid].min()),
        "mean_u_over_U0_xH_1_2.5": float(ur[mid].mean()),
        "step_vortex_min_u_over_U0": float(ur[step].min()),
        "step_vortex_at_x_over_H": float(xh[step][np.argmin(ur[step])]),
        "profile_min_u_over_U0": prof_min,
        "line_csv": os.path.join(a.workdir, "line.csv"),
        "profiles_csv": os.path.join(a.workdir, "profiles.csv"),
        "notes": [],
    }
    if conv_at is None:
        out["notes"].append(f"not converged to {prm.get('residual_tol', 1e-5)} in {iters} iterations")
    print(json.dumps(out))


if __name__ == "__main__":
    main()
