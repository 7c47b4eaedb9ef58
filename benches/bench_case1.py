#!/usr/bin/env python3
"""`make bench-case1`: the full-resolution Case 1's wall time per simulated second, before issue 27
(explicit dashpots at 0.054 T_R) against main, side by side on the same start state.

    python3 benches/bench_case1.py --before-bin DIR --before-scene FILE [--main-bin target/release]
        [--chain out/tsuchiya2002] [--work out/bench-case1] [--span 0.01] [--repeats 5]

1. The start state is a checkpoint of the full-resolution Case 1 chain (`make validate`, which
   writes out/tsuchiya2002/run/ckpt-*.h5) with the drift forming: simulated time between 0.5 and
   1.5 s. The first one found is copied to <work>/start/ and kept there for later runs. Where the
   chain has none, this script runs main's `snowdrift-couple --resume auto` in the chain's own
   folder to 0.52 s (the chain's `make validate` later goes on from there) and prints how long
   that took; the mesh, bed and no-snow air must exist (the Makefile target makes them).
2. From that state, `span` seconds of coupled time, alternating, `repeats` times each:
   - before: the build at the commit before issue 27 with that commit's own Case 1 scene
     (explicit dashpots, 50 DEM steps per CFD step, the step its stability analysis chose);
   - main: main with the contact laws the earlier build had (friction cap on the net force,
     constant directional rolling torque) added to the scene: the same physics at main's step;
   - main, defaults: main with its own Case 1 scene (the paper's friction cap, the elastic-plastic
     rolling spring), the cost a user pays today.
   The start state was written by main under its defaults; each variant gets a copy made to pass
   its binary's restart checks, the state itself untouched. For `main`, the run-scope fingerprint
   becomes its scene's (the rolling springs' stored torques are then unused). For `before`, whose
   build checks the whole scene's hash and the DEM step's bits: the mesh is made by that build's
   own snowdrift-mesh (same cells), the bed, no-snow air and checkpoint copies get that scene's
   hash, the checkpoint its DEM and CFD steps and its clock in those steps (read from a one-step
   probe run of that build from the bed), and its diagnostics the columns that build records. Each run starts from a fresh copy, 2 threads.
3. Each run's own split comes from its run folder's cost.tsv (wall, DEM, air, coupling, I/O).
   Prints each run, the medians per variant, the new defaults' cost, and as the last line
   `ratio before/after wall per simulated second: X`: the median over the repeats of before's
   wall per simulated second over main's, each pair measured back to back.
"""

from __future__ import annotations

import argparse
import csv
import glob
import os
import shutil
import statistics
import subprocess
import sys
import time

import h5py

WINDOW_S = (0.5, 1.5)
_RECORD = []


def say(text: str = "") -> None:
    """Print, and keep the line for the --record file (the last run's figures, committed)."""
    print(text, flush=True)
    for f in _RECORD:
        f.write(text + "\n")
        f.flush()


# Laws of the build before issue 27 that main has under other defaults (lib/scene/types.rs).
EARLIER_LAWS = 'friction_normal_force = "net"\nrolling = "cdt"\n'


def with_earlier_laws(text: str) -> str:
    """The scene text with EARLIER_LAWS in its [dem] table (made if it has none)."""
    lines = text.splitlines(keepends=True)
    for i, line in enumerate(lines):
        if line.strip() == "[dem]":
            return "".join(lines[: i + 1]) + EARLIER_LAWS + "".join(lines[i + 1:])
    return text + "\n[dem]\n" + EARLIER_LAWS


def ckpt_time(path: str) -> float:
    with h5py.File(path, "r") as f:
        return float(f["clock"].attrs["time_s"])


def run(cmd: list[str]) -> None:
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"failed ({r.returncode}): {' '.join(cmd)}\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}")


def start_state(a) -> str:
    """The kept start checkpoint, or one copied from the chain, or one the chain is run to."""
    start = os.path.join(a.work, "start")
    kept = sorted(glob.glob(os.path.join(start, "ckpt-*.h5")))
    if kept:
        return kept[0]
    run_dir = os.path.join(a.chain, "run")

    def in_window():
        found = [p for p in sorted(glob.glob(os.path.join(run_dir, "ckpt-*.h5")))
                 if WINDOW_S[0] <= ckpt_time(p) <= WINDOW_S[1]]
        return found[0] if found else None

    found = in_window()
    if found is None:
        t_to = WINDOW_S[0] + 0.02
        say(f"no checkpoint of {run_dir} between {WINDOW_S[0]} and {WINDOW_S[1]} s: "
              f"running the chain's coupled stage to {t_to} s")
        t0 = time.monotonic()
        run([os.path.join(a.main_bin, "snowdrift-couple"), "--scene", a.scene,
             "--mesh", os.path.join(a.chain, "mesh.h5"), "--bed", os.path.join(a.chain, "bed.h5"),
             "-o", run_dir, "--resume", "auto", "--until", str(t_to), "--quiet"])
        say(f"  made in {time.monotonic() - t0:.0f} s of wall time")
        found = in_window()
        if found is None:
            sys.exit(f"{run_dir}: still no checkpoint between {WINDOW_S[0]} and {WINDOW_S[1]} s")
    os.makedirs(start, exist_ok=True)
    shutil.copy2(found, start)
    shutil.copy2(os.path.join(run_dir, "flow0.h5"), start)
    return os.path.join(start, os.path.basename(found))


def keys_hash(main_bin: str, scene: str, work: str) -> str:
    out = os.path.join(work, "keys-run")
    run([os.path.join(main_bin, "snowdrift-validate"), "keys", "--scene", scene,
         "--scope", "run", "-o", out])
    with open(out) as f:
        return f.read().strip()


def copy_as(src: str, dst: str, scene_hash: str) -> str:
    """A copy of a checkpoint file that the earlier build takes for its own scene's."""
    shutil.copy2(src, dst)
    with h5py.File(dst, "r+") as f:
        f.attrs.modify("scene_hash", scene_hash)  # keeps the attribute's string type
    return dst


def prepare_before(a, ckpt: str) -> dict:
    """Mesh, bed, no-snow air and start checkpoint for the earlier build (cached)."""
    d = os.path.join(a.work, "before-inputs")
    start = os.path.join(d, "start", os.path.basename(ckpt))
    files = {"mesh": os.path.join(d, "mesh.h5"), "bed": os.path.join(d, "bed.h5"), "ckpt": start}
    if os.path.exists(start):
        return files
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(os.path.join(d, "start"))
    run([os.path.join(a.before_bin, "snowdrift-mesh"), "--scene", a.before_scene,
         "-o", files["mesh"]])
    with h5py.File(files["mesh"], "r") as f:
        h = f.attrs["scene_hash"]
        h = h.decode() if isinstance(h, bytes) else str(h)
    copy_as(os.path.join(a.chain, "bed.h5"), files["bed"], h)
    flow0 = os.path.join(os.path.dirname(ckpt), "flow0.h5")
    probe = os.path.join(d, "probe")
    os.makedirs(probe)
    copy_as(flow0, os.path.join(probe, "flow0.h5"), h)
    copy_as(flow0, os.path.join(d, "start", "flow0.h5"), h)
    r = subprocess.run([os.path.join(a.before_bin, "snowdrift-couple"), "--scene", a.before_scene,
                        "--mesh", files["mesh"], "--bed", files["bed"], "-o", probe,
                        "--max-cfd-steps", "1", "--quiet"], capture_output=True, text=True)
    made = sorted(glob.glob(os.path.join(probe, "ckpt-*.h5")))
    if not made:
        sys.exit(f"the earlier build's probe run wrote no checkpoint (exit {r.returncode}):\n"
                 f"{r.stdout[-2000:]}\n{r.stderr[-2000:]}")
    with h5py.File(made[-1], "r") as f:
        dt = f["clock"].attrs["dt_s"]
        coupling = dict(f["coupling"].attrs)
        cols = f["diagnostics"].attrs["columns"]
        cols = (cols.decode() if isinstance(cols, bytes) else str(cols)).split(",")
        units = {c: f["diagnostics"][c].attrs.get("units", "") for c in cols if c}
    copy_as(ckpt, start, h)
    with h5py.File(start, "r+") as f:
        # That build's clock is the CFD step count times its CFD step: the count is set to
        # the start time in its steps (the time moves by less than one step).
        clock = f["clock"].attrs
        dt_cfd = float(coupling["dt_cfd_s"])
        counter = round(float(clock["time_s"]) / dt_cfd)
        clock.modify("dt_s", dt)
        clock.modify("coupling_counter", counter)
        clock.modify("time_s", counter * dt_cfd)
        clock.modify("step", counter * int(coupling["dem_steps_per_cfd_step"]))
        for k in ("dem_steps_per_cfd_step", "dt_cfd_s", "dt_fraction"):
            f["coupling"].attrs.modify(k, coupling[k])
        g = f["diagnostics"]
        rows = len(g["time"])
        for c in list(g.keys()):
            if c not in units:
                del g[c]
        for c, u in units.items():
            if c not in g:
                g.create_dataset(c, data=[float("nan")] * rows)
                g[c].attrs["units"] = u
        g.attrs.modify("columns", ",".join(c for c in cols if c))
    shutil.rmtree(probe)
    return files


def one_run(name, binary, scene, ckpt, a, rep, fingerprint=None, mesh=None, bed=None):
    d = os.path.join(a.work, "runs", f"{name}-{rep}")
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    mine = os.path.join(d, os.path.basename(ckpt))
    shutil.copy2(ckpt, mine)
    shutil.copy2(os.path.join(os.path.dirname(ckpt), "flow0.h5"), d)
    if fingerprint is not None:
        with h5py.File(mine, "r+") as f:
            f.attrs.modify("keys_run", fingerprint)  # keeps the attribute's string type
    t_from = ckpt_time(ckpt)
    cmd = [os.path.join(binary, "snowdrift-couple"), "--scene", scene,
           "--mesh", mesh or os.path.join(a.chain, "mesh.h5"),
           "--bed", bed or os.path.join(a.chain, "bed.h5"),
           "-o", d, "--resume", mine, "--until", f"{t_from + a.span:.9f}", "--quiet",
           "--threads", str(a.threads)]
    t0 = time.monotonic()
    run(cmd)
    outer = time.monotonic() - t0
    # The folder is this run's alone: its rows (one per checkpoint written) are this run.
    with open(os.path.join(d, "cost.tsv")) as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    sim = sum(float(w["t_end_s"]) - float(w["t_start_s"]) for w in rows)
    r = {k: sum(float(w[k]) for w in rows) / sim
         for k in ("wall_s", "dem_s", "air_s", "coupling_s", "io_s")}
    r["dem_steps"] = sum(int(w["dem_steps"]) for w in rows)
    r["sim_s"] = sim
    r["process_s"] = outer
    shutil.rmtree(d)
    say(f"  {name:14s} run {rep + 1}: {r['wall_s']:8.0f} s wall per simulated s "
          f"(DEM {r['dem_s']:.0f}, air {r['air_s']:.0f}, coupling {r['coupling_s']:.0f}, "
          f"I/O {r['io_s']:.0f}); {r['dem_steps']} DEM steps over {sim:.4f} s; "
          f"process {outer:.1f} s")
    return r


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--before-bin", required=True)
    p.add_argument("--before-scene", required=True)
    p.add_argument("--before-rev", default="?")
    p.add_argument("--main-bin", default="target/release")
    p.add_argument("--scene", default="pipelines/tsuchiya2002.toml")
    p.add_argument("--chain", default="out/tsuchiya2002")
    p.add_argument("--work", default="out/bench-case1")
    p.add_argument("--span", type=float, default=0.01)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--record", help="also write the printed lines here")
    a = p.parse_args()
    if a.record:
        _RECORD.append(open(a.record, "w"))
        say(f"make bench-case1, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, "
            f"load average before {os.getloadavg()[0]:.1f}")
    os.makedirs(a.work, exist_ok=True)

    ckpt = start_state(a)
    same = os.path.join(a.work, "main-earlier-laws.toml")
    with open(a.scene) as f, open(same, "w") as g:
        g.write(with_earlier_laws(f.read()))
    fingerprint = keys_hash(a.main_bin, same, a.work)
    say(f"start: {ckpt} at t = {ckpt_time(ckpt):.4f} s; {a.span} s of coupled time per run, "
          f"{a.threads} threads, before = {a.before_rev}")

    bf = prepare_before(a, ckpt)
    variants = {
        "before": (a.before_bin, a.before_scene, bf["ckpt"], None, bf["mesh"], bf["bed"]),
        "main": (a.main_bin, same, ckpt, fingerprint, None, None),
        "main-defaults": (a.main_bin, a.scene, ckpt, None, None, None),
    }
    res = {k: [] for k in variants}
    for rep in range(a.repeats):
        for name, (b, s, c, fp, m, bd) in variants.items():
            res[name].append(one_run(name, b, s, c, a, rep, fp, m, bd))

    def med(name, key):
        return statistics.median(r[key] for r in res[name])

    say(f"\nwall time per simulated second, median of {a.repeats} "
          f"(DEM / air / coupling / I/O, s per simulated s):")
    for name in variants:
        dt = med(name, "sim_s") / (med(name, "dem_steps"))
        say(f"  {name:14s} {med(name, 'wall_s'):8.0f}  ({med(name, 'dem_s'):.0f} / "
              f"{med(name, 'air_s'):.0f} / {med(name, 'coupling_s'):.0f} / {med(name, 'io_s'):.0f}); "
              f"DEM dt {dt:.3e} s")
    pairs = [b["wall_s"] / m["wall_s"] for b, m in zip(res["before"], res["main"])]
    new = [b["wall_s"] / m["wall_s"] for b, m in zip(res["before"], res["main-defaults"])]
    say(f"main's own defaults (paper's friction cap, epsd rolling): ratio before/main-defaults "
          f"{statistics.median(new):.2f} (runs {', '.join(f'{x:.2f}' for x in new)})")
    say(f"runs' ratios before/main: {', '.join(f'{x:.2f}' for x in pairs)}")
    say(f"ratio before/after wall per simulated second: {statistics.median(pairs):.2f}")


if __name__ == "__main__":
    main()
