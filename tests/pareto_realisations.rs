//! Settings against the bed seed (lib/pareto/realisations.rs): the permutation test on
//! distance matrices whose answer is known by hand, and the report section on flat profiles
//! whose L2 differences are the differences of their levels.

use snowdrift::pareto::accuracy::Profile;
use snowdrift::pareto::realisations::{permutation_test, section, Run};

#[test]
fn permutation_test_against_hand_counts() {
    // 2 + 2: within 0.1, across 0.2. D = 0.2 - 0.1 = 0.1; the two other splits (and their
    // mirrors) pair each run with one of the other group: within 0.2, across (0.1 + 0.2 + 0.2
    // + 0.1) / 4 = 0.15, D = -0.05. So 2 of 6 splits reach D: p = 1/3.
    let d = vec![
        vec![0.0, 0.1, 0.2, 0.2],
        vec![0.1, 0.0, 0.2, 0.2],
        vec![0.2, 0.2, 0.0, 0.1],
        vec![0.2, 0.2, 0.1, 0.0],
    ];
    let (dobs, p, splits) = permutation_test(&d, 2);
    assert_eq!(splits, 6);
    assert!(
        (dobs - 0.1).abs() < 1e-12 && (p - 1.0 / 3.0).abs() < 1e-12,
        "{dobs} {p}"
    );
    // All runs equally far apart: every split has D = 0, so p = 1.
    let flat: Vec<Vec<f64>> = (0..6)
        .map(|i| (0..6).map(|j| if i == j { 0.0 } else { 0.3 }).collect())
        .collect();
    let (dobs, p, splits) = permutation_test(&flat, 3);
    assert_eq!(splits, 20);
    assert!(dobs.abs() < 1e-12 && (p - 1.0).abs() < 1e-12);
}

/// (id, change, a flat profile at `level`): L2 and largest bin between two of them are the
/// difference of their levels.
fn point(id: &str, change: &str, level: f64) -> (String, String, Profile) {
    let x: Vec<f64> = (0..10).map(|j| 0.05 + 0.3 * j as f64).collect();
    let profile = Profile {
        x_over_h: x.clone(),
        s_over_sd: vec![level; x.len()],
        peak_x_over_h: x[0],
        peak_s_over_sd: level,
    };
    (id.into(), change.into(), profile)
}

fn study(other: [f64; 3]) -> Vec<(String, String, Profile)> {
    let e = "dem.damping = \"explicit\"";
    vec![
        point("base", "", 1.00),
        point("base-seed2", "particles.seed = 2017", 1.02),
        point("base-seed3", "particles.seed = 2018", 1.04),
        // A point of another reading on one seed only: no group, left out.
        point("net-v1", "dem.cohesion_area = \"edem_linear_v1\"", 3.0),
        point("explicit", e, other[0]),
        point(
            "explicit-seed2",
            &format!("{e}, particles.seed = 2017"),
            other[1],
        ),
        point(
            "explicit-seed3",
            &format!("{e}, particles.seed = 2018"),
            other[2],
        ),
    ]
}

fn runs(points: &[(String, String, Profile)]) -> Vec<Run<'_>> {
    points
        .iter()
        .map(|(id, change, profile)| Run {
            id,
            change,
            profile,
        })
        .collect()
}

#[test]
fn a_setting_apart_from_its_seeds_is_told_and_one_among_them_is_not() {
    // Levels 1.50-1.54 against 1.00-1.04: every split but the true one (and its mirror) mixes
    // the groups, so p = 2/20 = 0.1, the smallest 3 + 3 runs can give.
    let md = section(&runs(&study([1.50, 1.52, 1.54])));
    println!("{md}");
    assert!(md.contains("Realisations: 3 (`base`, `base-seed2`, `base-seed3`) and 3 (`explicit`, `explicit-seed2`, `explicit-seed3`)"), "{md}");
    assert!(!md.contains("net-v1"), "{md}");
    assert!(md.contains("p = 0.10 (the smallest this design can give is 0.10): the setting's effect is distinguishable from the bed seed's (at the 10 % level)"), "{md}");
    // Interleaved levels: across differences 0.01-0.05, within 0.02-0.04; 8 of the 9 pairs
    // across lie within 0.04 (only 1.00 against 1.05 does not).
    let md = section(&runs(&study([1.01, 1.03, 1.05])));
    println!("{md}");
    assert!(
        md.contains("the setting's effect is not distinguishable from the bed seed's."),
        "{md}"
    );
    assert!(
        md.contains("8 of 9 pairs across within it in L2, 8 of 9 in the largest bin, not met"),
        "{md}"
    );
    // Per run: of the reference setting's, 1.02 and 1.04 lie within 0.04 of every other run
    // (1.00 is 0.05 from 1.05); of the other's, 1.01 and 1.03.
    assert!(md.contains("2 of 3 (`base-seed2`, `base-seed3`)"), "{md}");
    assert!(md.contains("2 of 3 (`explicit`, `explicit-seed2`)"), "{md}");
    assert!(
        md.contains("| within the reference setting | 3 | 0.027 | 0.020 - 0.040 |"),
        "{md}"
    );
    // Two seeds each: the design cannot reach 10 %, and says so.
    let mut two = study([1.50, 1.52, 1.54]);
    two.retain(|r| !r.0.ends_with("seed3"));
    let md = section(&runs(&two));
    assert!(
        md.contains("too few seeds for this test to tell at the 10 % level"),
        "{md}"
    );
    // One seed of the second setting: no section.
    two.retain(|r| r.0 != "explicit-seed2");
    assert!(section(&runs(&two)).is_empty());
}
