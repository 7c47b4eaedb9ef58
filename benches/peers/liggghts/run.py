#!/usr/bin/env python3
"""Run LIGGGHTS 3.8 on a snowdrift DEM scene and print one JSON line of figures.

    python3 run.py --particles bed.csv --params params.json --mode settle|throughput \
                   --steps N [--procs P] --workdir DIR

Inputs
  particles CSV: columns id,x,y,z,radius [m] (optional vx,vy,vz,wx,wy,wz);
      x downwind, y spanwise (periodic, width span_m), z up.
  params JSON: span_m, domain [xmin,xmax,zmin,zmax], boxes [[x0,x1,z0,z1],...]
      (building blocks, extruded over y), ground_z, dt_s, gravity,
      particle {density,E,nu}, wall {E,nu}, pp/pw {e,mu_s,mu_r,K},
      cohesion (bool), neighbor_skin_m; optional: y0_m (default 0: the slab
      is y0 <= y < y0 + span, input y wrapped into it), settle_ke_per_particle_J
      (default 2e-13 J, about 1 mm/s for a 3 mm particle of 30 kg/m^3),
      settle_check_every (steps, default 2000), mesh_segment_m (default 0.02:
      the wall faces are cut into x-segments no longer than this),
      primitive_walls [[kind, position], ...] (kind xplane|yplane|zplane: LIGGGHTS
      primitive planes instead of the STL mesh, as its users set up a flat roof; the
      ground_z and boxes of the same file must then describe the same planes for
      snowdrift, which has no plane wall but z = const: deep_bed.py writes both).

Model written (the LIGGGHTS equivalent of docs/design.md §3; what differs is listed
in "notes" of the output):
  pair_style gran model hertz tangential history [cohesion sjkr] rolling_friction cdt,
  the same for fix wall/gran on one STL mesh (ground plane + box faces) or, with
  primitive_walls, on one primitive plane each,
  boundary f p f (particles leaving in x or z are lost and counted),
  fix gravity, fix nve/sphere.  Atom type 1 = snow, type 2 = the wall material.

Modes
  settle: run in chunks of settle_check_every steps until the mean kinetic energy
      (translational + rotational) per particle of the bed region (above the
      support face, inside its x-range: bedstats.py rule 1; grains that fell off
      the roof do not count) drops below the threshold or
      --steps are used; writes DIR/settled.csv (id,x,y,z,radius,vx,vy,vz) and
      the bed figures of bedstats.py (the rule in its docstring).
  throughput: run --steps steps once; particle_steps_per_s uses LIGGGHTS's own
      "Loop time" (setup excluded) and the mean of the particle counts before
      and after.

Output: one JSON line on stdout (n_particles, steps, wall_s, particle_steps_per_s,
solid_fraction, ..., procs, liggghts_version, notes); LIGGGHTS's log is DIR/log.liggghts.
Exit 0 ok, 2 bad input, 3 LIGGGHTS failed.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import re
import resource
import shutil
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bedstats  # noqa: E402

LIGGGHTS_MIN_RESTITUTION = 0.06  # LIGGGHTS refuses e <= 0.05 (createCoeffRest sanity check)


def fail(code, msg):
    print(json.dumps({"error": msg}))
    sys.exit(code)


def read_particles(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        fail(2, f"{path}: no particles")
    for col in ("id", "x", "y", "z", "radius"):
        if col not in rows[0]:
            fail(2, f"{path}: missing column {col!r} (need id,x,y,z,radius)")
    p = {c: np.array([float(r[c]) for r in rows]) for c in rows[0].keys() if c}
    p["id"] = p["id"].astype(np.int64)
    return p


def rayleigh_step_s(r_min, rho, e_pa, nu):
    """T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766) (docs/design.md §3)."""
    g = e_pa / (2.0 * (1.0 + nu))
    return math.pi * r_min * math.sqrt(rho / g) / (0.1631 * nu + 0.8766)


def rect_triangles(corners, n_seg):
    """Two triangles per segment of the rectangle c0-c1-c2-c3, cut along c0->c1."""
    c0, c1, c2, c3 = (np.asarray(c, float) for c in corners)
    tris = []
    for k in range(n_seg):
        a, b = k / n_seg, (k + 1) / n_seg
        p0, p1 = c0 + a * (c1 - c0), c0 + b * (c1 - c0)
        q0, q1 = c3 + a * (c2 - c3), c3 + b * (c2 - c3)
        tris.append((p0, p1, q1))
        tris.append((p0, q1, q0))
    return tris


def wall_triangles(prm):
    """Ground plane over the domain and the faces of each box, extruded over the span."""
    y0 = prm.get("y0_m", 0.0)
    y1 = y0 + prm["span_m"]
    seg = prm.get("mesh_segment_m", 0.02)
    xmin, xmax, _zmin, _zmax = prm["domain"]
    gz = prm["ground_z"]
    tris = []

    def xface(xa, xb, z):  # horizontal face z = const, x from xa to xb
        n = max(1, math.ceil((xb - xa) / seg))
        return rect_triangles([(xa, y0, z), (xb, y0, z), (xb, y1, z), (xa, y1, z)], n)

    def zface(x, za, zb):  # vertical face x = const, z from za to zb
        n = max(1, math.ceil((zb - za) / seg))
        return rect_triangles([(x, y0, za), (x, y0, zb), (x, y1, zb), (x, y1, za)], n)

    tris += xface(xmin, xmax, gz)
    for x0, x1, z0, z1 in prm["boxes"]:
        tris += xface(x0, x1, z1)
        if z0 > gz + 1e-12:
            tris += xface(x0, x1, z0)
        tris += zface(x0, max(z0, gz), z1)
        tris += zface(x1, max(z0, gz), z1)
    return tris


def write_stl(path, tris):
    with open(path, "w") as f:
        f.write("solid walls\n")
        for a, b, c in tris:
            n = np.cross(b - a, c - a)
            n = n / np.linalg.norm(n)
            f.write(f"  facet normal {n[0]:.6e} {n[1]:.6e} {n[2]:.6e}\n    outer loop\n")
            for v in (a, b, c):
                f.write(f"      vertex {v[0]:.10e} {v[1]:.10e} {v[2]:.10e}\n")
            f.write("    endloop\n  endfacet\n")
        f.write("endsolid walls\n")


def write_data(path, p, prm):
    y0 = prm.get("y0_m", 0.0)
    span = prm["span_m"]
    xmin, xmax, zmin, zmax = prm["domain"]
    y = y0 + np.mod(p["y"] - y0, span)
    rho = prm["particle"]["density"]
    n = len(p["x"])
    has_v = all(c in p for c in ("vx", "vy", "vz"))
    with open(path, "w") as f:
        f.write("LIGGGHTS data file written by snowdrift benches/peers/liggghts/run.py\n\n")
        f.write(f"{n} atoms\n2 atom types\n\n")
        f.write(f"{xmin:.10e} {xmax:.10e} xlo xhi\n{y0:.10e} {y0 + span:.10e} ylo yhi\n")
        f.write(f"{zmin:.10e} {zmax:.10e} zlo zhi\n\nAtoms\n\n")
        # atom_style granular: id type diameter density x y z; LIGGGHTS ids start at 1.
        for i in range(n):
            f.write(
                f"{i + 1} 1 {2 * p['radius'][i]:.10e} {rho:.6e} "
                f"{p['x'][i]:.10e} {y[i]:.10e} {p['z'][i]:.10e}\n"
            )
        if has_v:
            f.write("\nVelocities\n\n")
            w = [p.get(c, np.zeros(n)) for c in ("wx", "wy", "wz")]
            for i in range(n):
                f.write(
                    f"{i + 1} {p['vx'][i]:.10e} {p['vy'][i]:.10e} {p['vz'][i]:.10e} "
                    f"{w[0][i]:.10e} {w[1][i]:.10e} {w[2][i]:.10e}\n"
                )


def input_script(prm, mode, steps, notes, support):
    pa, wa, pp, pw = prm["particle"], prm["wall"], prm["pp"], prm["pw"]
    e_pp, e_pw = pp["e"], pw["e"]
    if e_pp <= 0.05 or e_pw <= 0.05:
        notes.append(
            f"restitution raised to {LIGGGHTS_MIN_RESTITUTION} (asked pp {e_pp}, pw {e_pw}): "
            "LIGGGHTS 3.8 refuses e <= 0.05"
        )
        e_pp = max(e_pp, LIGGGHTS_MIN_RESTITUTION) if e_pp <= 0.05 else e_pp
        e_pw = max(e_pw, LIGGGHTS_MIN_RESTITUTION) if e_pw <= 0.05 else e_pw
    coh = bool(prm.get("cohesion", False))
    model = "model hertz tangential history" + (" cohesion sjkr" if coh else "") + " rolling_friction cdt"
    chunk = int(prm.get("settle_check_every", 2000))
    ke_thr = float(prm.get("settle_ke_per_particle_J", 2.0e-13))

    def pair(a, b):  # 2x2 per-type-pair matrix: 1-1 snow-snow, 1-2 = 2-1 = 2-2 snow-wall
        return f"2 {a:.8g} {b:.8g} {b:.8g} {b:.8g}"

    s = f"""# written by snowdrift benches/peers/liggghts/run.py, mode {mode}
units           si
atom_style      granular
atom_modify     map array
# E_snow = {pa['E']:.4g} Pa is below and E_wall = {wa['E']:.4g} Pa above LIGGGHTS's sanity range
soft_particles  yes
hard_particles  yes
boundary        f p f
newton          off
communicate     single vel yes
# the slab is a few diameters wide: split the domain along x only
processors      * 1 1
read_data       particles.data
neighbor        {prm['neighbor_skin_m']:.6e} bin
neigh_modify    delay 0

fix m1 all property/global youngsModulus peratomtype {pa['E']:.8g} {wa['E']:.8g}
fix m2 all property/global poissonsRatio peratomtype {pa['nu']:.8g} {wa['nu']:.8g}
fix m3 all property/global coefficientRestitution peratomtypepair {pair(e_pp, e_pw)}
fix m4 all property/global coefficientFriction peratomtypepair {pair(pp['mu_s'], pw['mu_s'])}
fix m5 all property/global coefficientRollingFriction peratomtypepair {pair(pp['mu_r'], pw['mu_r'])}
"""
    if coh:
        s += f"fix m6 all property/global cohesionEnergyDensity peratomtypepair {pair(pp['K'], pw['K'])}\n"
    sx0, sx1, bz = support
    bx0 = f"{sx0:.10e}" if math.isfinite(sx0) else "INF"
    bx1 = f"{sx1:.10e}" if math.isfinite(sx1) else "INF"
    s += f"""
pair_style      gran {model}
pair_coeff      * *
timestep        {prm['dt_s']:.10e}

"""
    prim = prm.get("primitive_walls")
    if prim:
        s += "# primitive planes (ground_z and boxes describe the same ones for snowdrift)\n"
        for k, (kind, pos) in enumerate(prim):
            s += f"fix wall{k} all wall/gran {model} primitive type 2 {kind} {float(pos):.10e}\n"
    else:
        s += f"""fix walls all mesh/surface file walls.stl type 2
fix wall all wall/gran {model} mesh n_meshes 1 meshes walls
"""
    s += f"""fix grav all gravity {prm['gravity']:.8g} vector 0.0 0.0 -1.0
fix integr all nve/sphere

# settle criterion: mean kinetic energy (translation + rotation) of the particles
# in the bed region (above the support face, inside its x-range; bedstats.py rule 1),
# so that grains falling off the roof edge do not keep the bed "moving"
region bedreg block {bx0} {bx1} INF INF {bz:.10e} INF units box
compute kea all ke/atom
compute era all erotate/sphere/atom
compute keb all reduce/region bedreg sum c_kea c_era
variable np equal count(all)
variable nb equal count(all,bedreg)
variable kemean equal (c_keb[1]+c_keb[2])/(v_nb+1e-300)
variable st equal step
thermo_style    custom step atoms v_nb c_keb[1] c_keb[2] v_kemean cpu
thermo_modify   lost ignore norm no
"""
    if mode == "settle":
        n_chunks = max(1, math.ceil(steps / chunk))
        s += f"""thermo          {chunk}
variable i loop {n_chunks}
label settle
run {chunk} pre no post no
if "${{kemean}} < {ke_thr:.6e}" then "jump SELF settled"
next i
jump SELF settle
label settled
print "SNOWDRIFT_SETTLE_END step ${{st}} kemean ${{kemean}} atoms ${{np}}"
write_dump all custom settled.dump id x y z radius vx vy vz modify sort id
"""
    else:
        s += f"""thermo          {max(1, steps // 10)}
run {steps}
print "SNOWDRIFT_RUN_END step ${{st}} kemean ${{kemean}} atoms ${{np}}"
"""
    return s


def launcher(procs, notes):
    exe = shutil.which("liggghts")
    if exe is None:
        fail(2, "liggghts not on PATH (Debian package liggghts)")
    if procs > 1:
        mpirun = shutil.which("mpirun")
        if mpirun is None:
            notes.append(f"mpirun not found: ran serial instead of {procs} procs")
            return [exe], 1
        cmd = [mpirun, "-np", str(procs), "--bind-to", "none"]
        if hasattr(os, "geteuid") and os.geteuid() == 0:
            cmd.append("--allow-run-as-root")
        return cmd + [exe], procs
    return [exe], 1


LOOP_RE = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def parse_log(text):
    loops = [(float(a), int(b), int(c), int(d)) for a, b, c, d in LOOP_RE.findall(text)]
    m = re.search(r"LIGGGHTS \(Version ([^,\)]+)", text)
    end = re.search(r"SNOWDRIFT_(?:SETTLE|RUN)_END step (\d+) kemean (\S+) atoms (\d+)", text)
    return loops, (m.group(1).strip() if m else None), end


def read_dump(path):
    with open(path) as f:
        lines = f.readlines()
    k = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[k].split()[2:]
    a = np.array([[float(v) for v in l.split()] for l in lines[k + 1 :]]).reshape(-1, len(cols))
    return {c: a[:, j] for j, c in enumerate(cols)}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--particles", required=True)
    ap.add_argument("--params", required=True)
    ap.add_argument("--mode", choices=["settle", "throughput"], required=True)
    ap.add_argument("--steps", type=int, required=True)
    ap.add_argument("--procs", type=int, default=1)
    ap.add_argument("--workdir", required=True)
    a = ap.parse_args()
    if a.steps < 1 or a.procs < 1:
        fail(2, "--steps and --procs must be >= 1")

    with open(a.params) as f:
        prm = json.load(f)
    for key in ("span_m", "domain", "boxes", "ground_z", "dt_s", "gravity", "particle", "wall", "pp", "pw"):
        if key not in prm:
            fail(2, f"{a.params}: missing key {key!r}")
    prm.setdefault("neighbor_skin_m", 0.0006)
    for w in prm.get("primitive_walls") or []:
        if len(w) != 2 or w[0] not in ("xplane", "yplane", "zplane"):
            fail(2, f"{a.params}: primitive_walls entry {w!r} is not [xplane|yplane|zplane, position]")
    p = read_particles(a.particles)
    n0 = len(p["x"])
    os.makedirs(a.workdir, exist_ok=True)
    notes = []

    write_data(os.path.join(a.workdir, "particles.data"), p, prm)
    if not prm.get("primitive_walls"):
        write_stl(os.path.join(a.workdir, "walls.stl"), wall_triangles(prm))
    support = bedstats.support_surface(p["x"], prm["boxes"], prm["ground_z"])
    script = input_script(prm, a.mode, a.steps, notes, support)
    with open(os.path.join(a.workdir, "in.liggghts"), "w") as f:
        f.write(script)
    if prm.get("cohesion"):
        notes.append(
            "cohesion sjkr: F = K * A with A the geometric intersection disc of the two spheres "
            "(about pi R delta for equal spheres, twice the Hertz area pi R* delta of docs/design.md §3); "
            "it is added to F_n before the Coulomb cap sees it"
        )
    notes.append(
        "rolling cdt: torque mu_r * k_n delta_n * R_i R_j/(R_i+R_j) (wall: R_i), elastic normal force only"
    )

    cmd, procs = launcher(a.procs, notes)
    load_before = os.getloadavg()[0]
    cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cmd += ["-in", "in.liggghts", "-log", "log.liggghts", "-nocite"]
    t0 = time.perf_counter()
    res = subprocess.run(cmd, cwd=a.workdir, capture_output=True, text=True)
    process_s = time.perf_counter() - t0
    cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    child_cpu_s = (cpu1.ru_utime + cpu1.ru_stime) - (cpu0.ru_utime + cpu0.ru_stime)
    with open(os.path.join(a.workdir, "screen.txt"), "w") as f:
        f.write(res.stdout + res.stderr)
    log_path = os.path.join(a.workdir, "log.liggghts")
    log = open(log_path).read() if os.path.exists(log_path) else ""
    if res.returncode != 0 or "ERROR" in log or "ERROR" in res.stdout:
        err = [l for l in (log + res.stdout + res.stderr).splitlines() if "ERROR" in l]
        fail(3, f"liggghts exit {res.returncode}: {err[:3] or res.stderr[-500:]} (log {log_path})")
    loops, version, end = parse_log(log)
    if not loops or end is None:
        fail(3, f"no run completed (log {log_path})")

    loop_s = sum(l[0] for l in loops)
    steps_done = sum(l[2] for l in loops)
    n_end = loops[-1][3]
    # atoms at the end of each chunk times its steps; the first chunk uses n0 and its end mean
    psteps = 0.0
    prev = n0
    for _t, _p, st, na in loops:
        psteps += st * 0.5 * (prev + na)
        prev = na
    t_r = rayleigh_step_s(float(p["radius"].min()), prm["particle"]["density"], prm["particle"]["E"], prm["particle"]["nu"])
    out = {
        "peer": "liggghts",
        "mode": a.mode,
        "n_particles": n0,
        "n_particles_end": n_end,
        "n_lost": n0 - n_end,
        "steps": steps_done,
        "dt_s": prm["dt_s"],
        "dt_over_rayleigh": prm["dt_s"] / t_r,
        "rayleigh_step_s": t_r,
        "wall_s": loop_s,
        "process_s": process_s,
        "particle_steps_per_s": psteps / loop_s if loop_s > 0 else None,
        "procs": procs,
        # a shared machine: the CPU share the peer got tells how far wall_s is inflated
        "child_cpu_s": child_cpu_s,
        "cpu_share": child_cpu_s / (process_s * procs),
        # per CPU-second of the peer's processes (includes its start-up and input reading)
        "particle_steps_per_cpu_s": psteps / child_cpu_s if child_cpu_s > 0 else None,
        "loadavg_1min_before": load_before,
        "cohesion": bool(prm.get("cohesion", False)),
        "liggghts_version": version,
        "ke_mean_bed_end_J": float(end.group(2)),
    }
    if a.mode == "settle":
        thr = float(prm.get("settle_ke_per_particle_J", 2.0e-13))
        out["settled"] = out["ke_mean_bed_end_J"] < thr
        out["settle_ke_per_particle_J"] = thr
        out["settle_time_s"] = steps_done * prm["dt_s"]
        d = read_dump(os.path.join(a.workdir, "settled.dump"))
        ids = p["id"][d["id"].astype(np.int64) - 1]
        vmag2 = d["vx"] ** 2 + d["vy"] ** 2 + d["vz"] ** 2
        out["v_rms_end_m_s"] = float(np.sqrt(vmag2.mean())) if len(vmag2) else None
        csv_path = os.path.join(a.workdir, "settled.csv")
        with open(csv_path, "w") as f:
            f.write("id,x,y,z,radius,vx,vy,vz\n")
            for j in range(len(ids)):
                f.write(
                    f"{ids[j]},{d['x'][j]:.9g},{d['y'][j]:.9g},{d['z'][j]:.9g},{d['radius'][j]:.9g},"
                    f"{d['vx'][j]:.6g},{d['vy'][j]:.6g},{d['vz'][j]:.6g}\n"
                )
        out["settled_csv"] = csv_path
        fig = bedstats.bed_figures(d["x"], d["z"], d["radius"], prm["span_m"], prm["boxes"], prm["ground_z"])
        out["solid_fraction"] = fig.get("solid_fraction")
        out["solid_fraction_core"] = fig.get("solid_fraction_core")
        out["bed"] = fig
        if not out["settled"]:
            notes.append(f"did not reach the KE threshold within {steps_done} steps")
    out["notes"] = notes
    print(json.dumps(out))


if __name__ == "__main__":
    main()
