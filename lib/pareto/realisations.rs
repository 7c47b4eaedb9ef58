//! Is a setting's effect on the final drift larger than the bed seed's? (issue 27's accuracy
//! check: the new DEM step against the old one, each run on several bed seeds.)
//!
//! Points whose changes differ only in `particles.seed` are realisations of one setting. For two
//! settings with at least two finished realisations each:
//! - the differences within each setting (every pair of its seeds) are the seed's scatter, and
//!   the differences across (every seed of one against every seed of the other) hold the
//!   setting's effect on top of it;
//! - the statistic is D = mean L2 across - mean L2 within. Were the setting without effect, the
//!   labels would be exchangeable: a permutation test (Fisher; every split of the pooled runs
//!   into groups of the same sizes) gives p, the share of splits with a D at least the one
//!   observed. With 3 + 3 runs there are 20 splits, so p cannot fall below 0.1: the test can
//!   say "not distinguishable", and "distinguishable" only at the 10 % level;
//! - issue 27's own test as written is reported beside it: each realisation of the second
//!   setting against each of the first, no further than the first's seeds from one another.

use super::accuracy::Profile;
use std::fmt::Write;

/// One finished run of a study, as the comparison sees it.
#[derive(Clone, Copy, Debug)]
pub struct Run<'a> {
    pub id: &'a str,
    /// The keys it sets, "key = value, ..." (the bed seed among them, if any).
    pub change: &'a str,
    pub profile: &'a Profile,
}

/// The setting of a point: its change without the bed seed.
fn setting(change: &str) -> String {
    change
        .split(", ")
        .filter(|kv| !kv.trim_start().starts_with("particles.seed ="))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Runs grouped by setting in the given order; groups of two or more.
fn groups<'r, 'a>(rows: &'r [Run<'a>]) -> Vec<(String, Vec<&'r Run<'a>>)> {
    let mut gs: Vec<(String, Vec<&Run>)> = vec![];
    for r in rows {
        let s = setting(r.change);
        match gs.iter_mut().find(|g| g.0 == s) {
            Some(g) => g.1.push(r),
            None => gs.push((s, vec![r])),
        }
    }
    gs.retain(|g| g.1.len() >= 2);
    gs
}

/// The permutation test of D on a symmetric matrix of L2 differences `d` of `n_a + n_b` runs,
/// the first `n_a` of group A: (D observed, p, number of splits).
pub fn permutation_test(d: &[Vec<f64>], n_a: usize) -> (f64, f64, usize) {
    let n = d.len();
    assert!(
        n <= 20 && n_a >= 2 && n - n_a >= 2,
        "2 to 18 runs per group, 20 in all"
    );
    let stat = |in_a: u32| {
        let (mut cross, mut nc, mut within, mut nw) = (0.0, 0, 0.0, 0);
        for i in 0..n {
            for j in i + 1..n {
                if (in_a >> i & 1) == (in_a >> j & 1) {
                    within += d[i][j];
                    nw += 1;
                } else {
                    cross += d[i][j];
                    nc += 1;
                }
            }
        }
        cross / nc as f64 - within / nw as f64
    };
    let observed = stat((1u32 << n_a) - 1);
    let (mut splits, mut at_least) = (0usize, 0usize);
    for mask in 0u32..1 << n {
        if mask.count_ones() as usize == n_a {
            splits += 1;
            // The tolerance keeps the observed split itself (and its mirror) counted.
            if stat(mask) >= observed - 1e-12 {
                at_least += 1;
            }
        }
    }
    (observed, at_least as f64 / splits as f64, splits)
}

fn label(s: &str) -> String {
    if s.is_empty() {
        "the reference setting".into()
    } else {
        format!("`{s}`")
    }
}

/// The report's section for every two settings with two or more realisations (empty if none).
pub fn section(rows: &[Run]) -> String {
    let gs = groups(rows);
    let mut s = String::new();
    for (ia, (sa, a)) in gs.iter().enumerate() {
        for (sb, b) in &gs[ia + 1..] {
            let runs: Vec<&Run> = a.iter().chain(b.iter()).copied().collect();
            // Every pair's (L2, largest bin) once; a's runs first, then b's.
            let Some(m) = runs
                .iter()
                .map(|x| {
                    runs.iter()
                        .map(|y| x.profile.difference(y.profile).filter(|d| d.0.is_finite()))
                        .collect::<Option<Vec<_>>>()
                })
                .collect::<Option<Vec<_>>>()
            else {
                continue;
            };
            let d: Vec<Vec<f64>> = m.iter().map(|r| r.iter().map(|p| p.0).collect()).collect();
            let na = a.len();
            let within = |lo: usize, hi: usize| -> Vec<(f64, f64)> {
                (lo..hi)
                    .flat_map(|i| (i + 1..hi).map(move |j| (i, j)))
                    .map(|(i, j)| m[i][j])
                    .collect()
            };
            let (wa, wb) = (within(0, na), within(na, runs.len()));
            // a x b, a outer: index k is (k / b.len(), k % b.len()).
            let cross: Vec<(f64, f64)> = (0..na)
                .flat_map(|i| (na..runs.len()).map(move |j| (i, j)))
                .map(|(i, j)| m[i][j])
                .collect();
            let mean = |v: &[(f64, f64)]| v.iter().map(|p| p.0).sum::<f64>() / v.len() as f64;
            let range = |v: &[(f64, f64)], k: usize| {
                let pick = |p: &(f64, f64)| if k == 0 { p.0 } else { p.1 };
                let lo = v.iter().map(pick).fold(f64::INFINITY, f64::min);
                let hi = v.iter().map(pick).fold(0.0, f64::max);
                format!("{lo:.3} - {hi:.3}")
            };
            let (dobs, p, splits) = permutation_test(&d, a.len());
            // Equal groups: a split and its mirror give the same D.
            let min_p = if a.len() == b.len() { 2.0 } else { 1.0 } / splits as f64;
            // Issue 27 as written: every run of one setting against every run of the other, no
            // further apart than the yardstick setting's seeds are from one another.
            // `tested` are the runs held to the yardstick, `tested_first` whether they are the
            // first index of `cross` (a x b, a outer).
            let test = |yard: &[(f64, f64)], name: &str, tested: &[&Run], tested_first: bool| {
                let (l2, bin) = yard
                    .iter()
                    .fold((0.0f64, 0.0f64), |m, p| (m.0.max(p.0), m.1.max(p.1)));
                let in_l2 = cross.iter().filter(|p| p.0 <= l2).count();
                let in_bin = cross.iter().filter(|p| p.1 <= bin).count();
                // A run meets the test when it is within the yardstick of every run of the
                // other setting, in both measures.
                let meets: Vec<String> = tested
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| {
                        cross.iter().enumerate().all(|(k, p)| {
                            let mine = if tested_first {
                                k / b.len()
                            } else {
                                k % b.len()
                            };
                            mine != *i || (p.0 <= l2 && p.1 <= bin)
                        })
                    })
                    .map(|(_, r)| format!("`{}`", r.id))
                    .collect();
                format!(
                    "with {name}'s seeds as the yardstick (L2 {l2:.3}, largest bin {bin:.3}): \
                     {in_l2} of {n} pairs across within it in L2, {in_bin} of {n} in the \
                     largest bin, {}; runs within it from every run of {name}: {} of {}{}",
                    if in_l2 == cross.len() && in_bin == cross.len() {
                        "met"
                    } else {
                        "not met"
                    },
                    meets.len(),
                    tested.len(),
                    if meets.is_empty() {
                        String::new()
                    } else {
                        format!(" ({})", meets.join(", "))
                    },
                    n = cross.len()
                )
            };
            let ids = |g: &[&Run]| {
                g.iter()
                    .map(|r| format!("`{}`", r.id))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let _ = write!(
                s,
                "\n### {} against {}\n\n\
                 Realisations: {} ({}) and {} ({}).\n\n\
                 | pairs | number | mean L2 | L2 range | largest-bin range |\n|---|---|---|---|---|\n\
                 | within {} | {} | {:.3} | {} | {} |\n\
                 | within {} | {} | {:.3} | {} | {} |\n\
                 | across | {} | {:.3} | {} | {} |\n\n",
                label(sb),
                label(sa),
                a.len(),
                ids(a),
                b.len(),
                ids(b),
                label(sa),
                wa.len(),
                mean(&wa),
                range(&wa, 0),
                range(&wa, 1),
                label(sb),
                wb.len(),
                mean(&wb),
                range(&wb, 0),
                range(&wb, 1),
                cross.len(),
                mean(&cross),
                range(&cross, 0),
                range(&cross, 1),
            );
            let verdict = if min_p > 0.1 + 1e-12 {
                "too few seeds for this test to tell at the 10 % level".to_string()
            } else if p <= 0.1 + 1e-12 {
                format!(
                    "the setting's effect is distinguishable from the bed seed's (at the {:.0} % \
                     level)",
                    100.0 * p
                )
            } else {
                "the setting's effect is not distinguishable from the bed seed's".to_string()
            };
            let _ = writeln!(
                s,
                "- Across minus within, mean L2: D = {dobs:+.3}; permutation test over the {splits} \
                 splits of the {} runs: p = {p:.2} (the smallest this design can give is \
                 {min_p:.2}): {verdict}.\n\
                 - Issue 27's test as written (each run of one setting no further from each run of \
                 the other than the yardstick's seeds are from one another), {}; {}.",
                runs.len(),
                test(&wb, &label(sb), a, true),
                test(&wa, &label(sa), b, false),
            );
        }
    }
    if s.is_empty() {
        return s;
    }
    format!(
        "\n## Settings against the bed seed\n\nSettings run on two or more bed seeds \
         (lib/pareto/realisations.rs): the L2 and largest-bin differences of s/S_d within each \
         setting and across the two, and whether the setting moves the drift further than \
         another bed does.\n{s}"
    )
}
