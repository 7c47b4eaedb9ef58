//! Coarse graining (`[dem] coarse_grain_factor`, lib/dem/coarse_grain.rs): a parcel of l d for
//! l^3 grains. Terminal velocity of a parcel through the coupling chain against the real grain's
//! root of Eq. (8); drag per unit bed volume independent of l; contact and cohesion forces at the
//! similar overlap scale as l^2 (Bierwisch et al. 2009; Sakai et al. 2012); l = 1 unchanged; the
//! scene key's validation.

mod common;

use common::fall::{self, D, MU_F, RHO_F, RHO_P};
use snowdrift::coupling::drag::{DragLaw, Parcel, SchillerNaumann};
use snowdrift::coupling::{Coupler, CouplingConfig, DragModel, FluidProps, ParticleState};
use snowdrift::dem::contact::{CdtRolling, ContactInput, ContactLaw, HertzMindlin, LinearCohesion};
use snowdrift::dem::{CoarseGrain, DiameterDistribution, MaterialTable};
use snowdrift::mesh::Grid;
use snowdrift::scene::{Scene, SceneError};
use std::f64::consts::PI;
use std::path::Path;

#[test]
fn parcel_terminal_velocity_equals_the_real_grains() {
    let v_root = fall::terminal_root(D);
    for l in [1.0f64, 1.5, 2.0, 3.0] {
        let v = fall::coupled_fall_speed(l, 0.05);
        println!(
            "terminal velocity, l = {l}: parcel {v:.5} m/s, real grain's root of Eq. (8) {v_root:.5} m/s ({:+.3} %)",
            100.0 * (v / v_root - 1.0)
        );
        assert!((v / v_root - 1.0).abs() < 0.01, "l = {l}: {v} vs {v_root}");
    }
    // Without the drag scaling a 6 mm parcel falls at a 6 mm grain's speed, far from the root:
    // the test can tell the two apart.
    let unscaled = fall::terminal_root(2.0 * D);
    println!("a 6 mm grain (no parcel scaling) would fall at {unscaled:.4} m/s");
    assert!(unscaled / v_root - 1.0 > 0.2);
}

#[test]
fn parcel_drag_is_l_cubed_the_real_grains_and_l1_is_bit_identical() {
    let f = FluidProps {
        rho: RHO_F,
        mu: MU_F,
    };
    let law = SchillerNaumann;
    for &(alpha, speed) in &[(1.0, 0.3), (0.7, 2.0), (0.45, 11.0), (1.0, 40.0)] {
        let (b1, db1) = law.beta(&f, D, alpha, speed);
        let p1 = Parcel::new(&law, 1.0).beta(&f, D, alpha, speed);
        assert_eq!(
            (p1.0.to_bits(), p1.1.to_bits()),
            (b1.to_bits(), db1.to_bits())
        );
        let (b2, db2) = Parcel::new(&law, 2.0).beta(&f, 2.0 * D, alpha, speed);
        assert!((b2 / (8.0 * b1) - 1.0).abs() < 1e-14, "{b2} vs 8 x {b1}");
        assert!((db2 / (8.0 * db1) - 1.0).abs() < 1e-12 || db1 == 0.0);
    }
}

/// Particles on a cubic lattice of spacing s in x, y, z filling [x0, x0 + n s]^2 in x-z, the slab
/// span in y; returns (x, z, r) and the filled volume.
fn lattice(d: f64, s: f64, x0: f64, n: usize, span: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>, f64) {
    let ny = (span / s).round() as usize;
    let (mut x, mut z, mut r) = (vec![], vec![], vec![]);
    for i in 0..n {
        for k in 0..n {
            for _ in 0..ny {
                x.push(x0 + (i as f64 + 0.5) * s);
                z.push(x0 + (k as f64 + 0.5) * s);
                r.push(0.5 * d);
            }
        }
    }
    let side = n as f64 * s;
    (x, z, r, side * side * span)
}

#[test]
fn drag_per_unit_bed_volume_does_not_depend_on_l() {
    // Cells of 24 mm; lattice spacing 4 mm for grains, 4 l mm for parcels: the same solid
    // fraction (pi/6)(3/4)^3 = 0.221 everywhere, air at 5 m/s through the still bed.
    let (h, span) = (0.024, 0.024);
    let grid = Grid::uniform(10, 10, 10.0 * h, 10.0 * h, span);
    let mut per_volume = vec![];
    for l in [1.0f64, 2.0, 3.0] {
        let s = 4.0e-3 * l;
        let n = (0.096 / s).round() as usize;
        let (x, z, r, vol) = lattice(l * D, s, 0.072, n, span);
        let mut cfg = CouplingConfig {
            drag: DragModel::from_name("zhao2016").unwrap(),
            gravity: [0.0, 0.0],
            coarse_grain: l,
            ..Default::default()
        };
        cfg.fluid = FluidProps {
            rho: RHO_F,
            mu: MU_F,
        };
        let mut c = Coupler::new(cfg);
        c.update_void_fraction(&grid, &x, &z, &r).unwrap();
        c.update_pressure_gradient(&grid, &[0.0; 100]).unwrap();
        let u = vec![5.0; 11 * 10];
        let w = vec![0.0; 10 * 11];
        let zero = vec![0.0; x.len()];
        let st = ParticleState {
            x: &x,
            z: &z,
            radius: &r,
            v: [&zero, &zero, &zero],
        };
        c.particle_forces(&grid, &u, &w, &st, None).unwrap();
        // fixed order sum
        let fx: f64 = c.forces.drag[0].iter().sum();
        println!(
            "l = {l}: {} parcels, drag {fx:.5e} N over {vol:.4e} m^3 = {:.4} N/m^3",
            x.len(),
            fx / vol
        );
        per_volume.push(fx / vol);
    }
    // Expected: n_grains per m^3 x single-grain drag at the bed's alpha_F (Eqs. 6-8).
    let phi = PI / 6.0 * 0.75f64.powi(3);
    let alpha = 1.0 - phi;
    let grains_per_m3 = 1.0 / (4.0e-3f64).powi(3);
    let re = alpha * RHO_F * D * 5.0 / MU_F;
    let single = 0.5 * fall::cd(re) * RHO_F * PI * D * D / 4.0 * 25.0;
    let expected = grains_per_m3 * single;
    println!("expected n F(d, alpha_F = {alpha:.4}) = {expected:.4} N/m^3");
    for (i, v) in per_volume.iter().enumerate() {
        assert!(
            (v / per_volume[0] - 1.0).abs() < 0.01,
            "l index {i}: {v} vs l = 1 {}",
            per_volume[0]
        );
        assert!(
            (v / expected - 1.0).abs() < 0.02,
            "l index {i}: {v} vs {expected}"
        );
    }
}

#[test]
fn contact_and_cohesion_forces_scale_as_l_squared_at_the_similar_overlap() {
    let t = MaterialTable::zhao2016();
    let pp = *t.pair(0, 0);
    let law = HertzMindlin {
        cohesion: LinearCohesion::default(),
        rolling: CdtRolling,
        clip_attractive: false,
        friction_normal_force: Default::default(),
    };
    let elastic = HertzMindlin {
        cohesion: snowdrift::dem::contact::NoCohesion,
        rolling: CdtRolling,
        clip_attractive: false,
        friction_normal_force: Default::default(),
    };
    let input = |l: f64| {
        let r = 0.5 * l * D;
        let m = RHO_P * PI / 6.0 * (l * D).powi(3);
        ContactInput {
            n: [0.0, 0.0, 1.0],
            delta: l * 2.0e-5,
            v_rel: [0.0; 3],
            w_rel: [0.0; 3],
            r_i: r,
            r_j: r,
            r_star: 0.5 * r,
            m_star: 0.5 * m,
            inv_inertia_i: 1.0 / (0.4 * m * r * r),
            inv_inertia_j: 1.0 / (0.4 * m * r * r),
            dt: 1e-6,
        }
    };
    let fz = |lw: &dyn ContactLaw, l: f64| {
        lw.evaluate(
            &input(l),
            &pp,
            &mut snowdrift::dem::contact::ContactHistory::default(),
        )
        .force_i[2]
    };
    let cg = CoarseGrain::new(2.0).unwrap();
    assert_eq!(cg.cohesion_energy_density_factor(), 1.0);
    for l in [1.5f64, 2.0, 3.0] {
        let (f1, fl) = (fz(&law, 1.0), fz(&law, l));
        let (e1, el) = (fz(&elastic, 1.0), fz(&elastic, l));
        let (c1, cl) = (e1 - f1, el - fl);
        println!(
            "l = {l}: net normal force ratio {:.6}, cohesion ratio {:.6}, l^2 = {}",
            fl / f1,
            cl / c1,
            l * l
        );
        assert!((fl / f1 / (l * l) - 1.0).abs() < 1e-12);
        assert!((cl / c1 / (l * l) - 1.0).abs() < 1e-12);
        assert!(c1 > 0.0, "the cohesion term is there to scale");
    }
}

#[test]
fn parcel_diameters_and_counts() {
    let d = DiameterDistribution::zhao2016();
    let one = CoarseGrain::default();
    assert_eq!(one.parcel_diameters(&d), d);
    let cg = CoarseGrain::new(2.0).unwrap();
    let p = cg.parcel_diameters(&d);
    assert_eq!((p.mean_m, p.std_m, p.trunc_sigmas), (6.0e-3, 0.1e-3, 3.0));
    assert_eq!(cg.grains_per_parcel(), 8.0);
    assert_eq!(cg.parcels_for(8000.0), 1000.0);
    assert_eq!(cg.real_diameter(6.0e-3), 3.0e-3);
    assert!(CoarseGrain::new(0.5).is_err());
    assert!(CoarseGrain::new(f64::NAN).is_err());
}

fn quick_with(extra_dem: &str, span: f64) -> Result<Scene, SceneError> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("pipelines/quick.toml"))
        .unwrap()
        .replace("span_m = 0.011", &format!("span_m = {span}"))
        .replace("[settle]", &format!("[dem]\n{extra_dem}\n\n[settle]"));
    Scene::parse(&text, Path::new("cg.toml"))
}

#[test]
fn scene_key_default_keeps_the_fingerprint_and_bad_values_are_named() {
    let plain = quick_with("", 0.011).unwrap();
    let unit = quick_with("coarse_grain_factor = 1.0", 0.011).unwrap();
    assert_eq!(plain.fingerprint(), unit.fingerprint());
    assert_eq!(plain.dem.coarse_grain_factor, 1.0);
    let two = quick_with("coarse_grain_factor = 2.0", 0.02).unwrap();
    assert_ne!(two.fingerprint(), plain.fingerprint());
    for (v, span) in [("0.5", 0.02), ("9", 0.2)] {
        let e = quick_with(&format!("coarse_grain_factor = {v}"), span)
            .unwrap_err()
            .to_string();
        println!("{e}");
        assert!(
            e.contains("cg.toml")
                && e.contains("dem.coarse_grain_factor")
                && e.contains(v)
                && e.contains("[1, 4]"),
            "{e}"
        );
    }
    // l = 3 needs a slab of two neighbour cutoffs: 2 (9.45 mm + 0.2 x 9 mm skin) = 22.5 mm
    let e = quick_with("coarse_grain_factor = 3", 0.011)
        .unwrap_err()
        .to_string();
    println!("{e}");
    assert!(e.contains("geometry.span_m") && e.contains("parcel"), "{e}");
    assert!(quick_with("coarse_grain_factor = 3", 0.019).is_err());
    assert!(quick_with("coarse_grain_factor = 3", 0.023).is_ok());
}
