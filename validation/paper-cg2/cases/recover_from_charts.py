#!/usr/bin/env python3
"""One-off: the records of the coarse-grained paper cases run before records were kept.

The chains' folders of these runs were lost with the machine they ran on (2026-12-24). What the
paper report read of them survives in git: the scalar figures in ../cases.csv (to the digits
printed there) and each final s/s_max profile as the polyline of ../fig11.svg (Table 3) and
../fig12.svg (Table 4). Chart pixels are whole numbers: over 496 px for s/s_max 0-1.05 a value
is known to +-0.0011, far below the realisation scatter (L2 0.03) the verdicts use. Bins are
snapped to their centres, 0.05 + 0.1 k H. Case 1 appears in both charts; the script checks that
the two readings agree. The scene hashes are those the cases' own reports printed
(validation/paper/<case>/report.md), so a record stands only while its scene is unchanged.

Run from the repository root: python3 validation/paper-cg2/cases/recover_from_charts.py
"""
import csv, json, re, sys

R = "validation/paper-cg2"
SOURCE_COMMIT = "1478865"  # the commit whose charts and cases.csv were read
LABELS = {
    "Case 1": "tsuchiya2002-cg2",
    "Case 2": "zhao2016-case2-cg2",
    "Case 3": "zhao2016-case3-cg2",
    "Table 4, h0 0.05 m": "zhao2016-table4-h050-cg2",
    "Table 4, h0 0.075 m": "zhao2016-table4-h075-cg2",
}
# Wall time of the coupled run where validation/README.md gives it for the whole run.
WALL_S = {"zhao2016-case2-cg2": 1145.0}  # "2.1 s, 1,145 s of wall for the coupled run"
REPORTS = {
    "tsuchiya2002-cg2": "validation/case1-cg2/report.md",
    "tsuchiya2002-seed2-cg2": "validation/paper/tsuchiya2002-seed2-cg2/report.md",
}


def axis(svg, vertical):
    """Pixel -> value of one axis from its tick labels (least squares over every tick)."""
    pat = r'<text x="(\d+)" y="(\d+)" dy="([^"]+)" text-anchor="(end|middle)"[^>]*>\s*(-?\d+\.\d)\s*</text>'
    ticks = [(int(x), int(y), float(v)) for x, y, dy, a, v in re.findall(pat, svg)
             if (a == "end") == vertical]
    px = [t[1] if vertical else t[0] for t in ticks]
    val = [t[2] for t in ticks]
    n = len(px)
    mp, mv = sum(px) / n, sum(val) / n
    slope = sum((p - mp) * (v - mv) for p, v in zip(px, val)) / sum((p - mp) ** 2 for p in px)
    return lambda p: mv + slope * (p - mp), abs(1 / slope)


def series(path):
    svg = open(path).read()
    fy, ppu = axis(svg, True)
    fx, _ = axis(svg, False)
    lines = re.findall(r'stroke="(#[0-9A-F]{6})" stroke-width="2" points="([^"]+)"', svg)
    legend = re.findall(r'<text x="129"[^>]*>\s*(.+?) \(t = [0-9.]+ s\)\s*</text>', svg)
    data = [(c, pts) for c, pts in lines if len(pts.split()) > 2]
    keys = [c for c, pts in lines if len(pts.split()) == 2]
    assert len(legend) == len(keys) == len(data), (path, legend, keys)
    out = {}
    for label, colour in zip(legend, keys):
        pts = next(p for c, p in data if c == colour)
        xs, ss = [], []
        for xy in pts.split():
            x, y = map(int, xy.split(","))
            xh = round((fx(x) - 0.05) / 0.1) * 0.1 + 0.05
            xs.append(round(xh, 2))
            ss.append(round(fy(y), 4))
        out[label] = (xs, ss)
    return out, 0.5 / ppu


def report_hash_and_producer(path):
    t = open(path).read()
    h = re.search(r"hash `([0-9a-f]{16})`", t).group(1)
    p = re.search(r"produced by (.+?) on (\S+)", t)
    return h, p.group(1), p.group(2)


def main():
    rows = {r["case"]: r for r in csv.DictReader(open(f"{R}/cases.csv"))}
    profiles, err = {}, 0.0
    for f in ("fig11.svg", "fig12.svg"):
        s, e = series(f"{R}/{f}")
        err = max(err, e)
        for label, xy in s.items():
            name = LABELS[label]
            if name in profiles:
                d = max(abs(a - b) for a, b in zip(profiles[name][1], xy[1]))
                assert d <= 2 * e + 1e-9, f"{name}: the two charts differ by {d}"
            profiles[name] = xy
    per_m = float(re.search(r"n0 / h0 = (\d+) grains per m", open(f"{R}/report.md").read()).group(1))
    for name, (xs, ss) in profiles.items():
        r = rows[name]
        rep = REPORTS.get(name, f"validation/paper/{name}/report.md")
        h, producer, when = report_hash_and_producer(rep)
        num = lambda k: float(r[k]) if r[k] not in ("", "-") else None
        rec = {
            "name": name,
            "scene": f"pipelines/{name}.toml",
            "scene_hash": h,
            "producer": producer,
            "written": when,
            "source": f"recovered from {R}/fig11.svg, fig12.svg and cases.csv of commit "
                      f"{SOURCE_COMMIT} (s/s_max to +-{err:.4f}; the chain's folder was lost)",
            "t_end_s": num("t_end_s"),
            "t_stable_s": num("t_stable_s"),
            "x_over_h": xs,
            "s_over_smax": ss,
            # Case 1's start count from the report's n0 / h0; the others' are not kept.
            "n0_per_0.011m": per_m * 0.1 if name == "tsuchiya2002-cg2" else None,
            "n_c_per_0.011m": num("grains_on_roof_per_0.011m"),
            "mean_ke_j": num("mean_ke_j"),
            "l2_vs_case1": num("l2_vs_case1"),
            "max_bin_vs_case1": num("max_bin_vs_case1"),
            "coupled_wall_s": WALL_S.get(name),
        }
        json.dump(rec, open(f"{R}/cases/{name}.json", "w"), indent=2)
        open(f"{R}/cases/{name}.json", "a").write("\n")
        print(f"wrote {R}/cases/{name}.json ({len(xs)} bins)")
    # Case 1's second seed: only its difference from Case 1 was printed ("0.029", and 0.059 for
    # twice it, so 0.02925-0.02975); its profile was not charted.
    name = "tsuchiya2002-seed2-cg2"
    h, producer, when = report_hash_and_producer(REPORTS[name])
    seed2 = open(f"{R}/report.md").read()
    assert "against 0.059 (twice the 0.029 between two realisations" in seed2
    rec = {
        "name": name, "scene": f"pipelines/{name}.toml", "scene_hash": h,
        "producer": producer, "written": when,
        "source": f"recovered from {R}/report.md of commit {SOURCE_COMMIT}: its L2 from Case 1 "
                  "only (printed 0.029, twice it 0.059); no profile",
        "t_end_s": None, "t_stable_s": None, "x_over_h": [], "s_over_smax": [],
        "n0_per_0.011m": None, "n_c_per_0.011m": None, "mean_ke_j": None,
        "l2_vs_case1": 0.0295, "max_bin_vs_case1": None,
    }
    json.dump(rec, open(f"{R}/cases/{name}.json", "w"), indent=2)
    open(f"{R}/cases/{name}.json", "a").write("\n")
    print(f"wrote {R}/cases/{name}.json (its L2 only)")


if __name__ == "__main__":
    sys.exit(main())
