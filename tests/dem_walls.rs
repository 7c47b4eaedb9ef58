//! Wall geometry: the ground plane and the roof blocks (faces, edges, deep penetration), and a
//! grain resting on a roof block under gravity with the Hertz overlap of its weight.

use snowdrift::dem::walls::stepped_roof;
use snowdrift::dem::{
    BlowupLimits, ContactModelSpec, DemConfig, DemRng, Domain, MaterialTable, Wall, WallShape,
    World,
};

fn block() -> Wall {
    Wall {
        shape: WallShape::BoxXZ {
            x0: 0.0,
            x1: 2.7,
            z0: 0.0,
            z1: 0.9,
        },
        material: 1,
    }
}

#[test]
fn box_faces_edges_and_inside() {
    let r = 1.5e-3;
    let b = block();
    // On the top face: normal +z, overlap 0.1 mm.
    let (n, d) = b.contact([1.0, 0.004, 0.9 + r - 1e-4], r).unwrap();
    assert_eq!(n, [0.0, 0.0, 1.0]);
    assert!((d - 1e-4).abs() < 1e-15);
    // On the windward face (x = 0): normal -x.
    let (n, d) = b.contact([-r + 2e-4, 0.004, 0.5], r).unwrap();
    assert_eq!(n, [-1.0, 0.0, 0.0]);
    assert!((d - 2e-4).abs() < 1e-15);
    // At the leeward top edge (x = 2.7, z = 0.9), 45 degrees out: normal along the diagonal.
    let s = (r - 1e-4) / 2f64.sqrt();
    let (n, d) = b.contact([2.7 + s, 0.004, 0.9 + s], r).unwrap();
    let h = 1.0 / 2f64.sqrt();
    assert!((n[0] - h).abs() < 1e-12 && n[1] == 0.0 && (n[2] - h).abs() < 1e-12);
    assert!((d - 1e-4).abs() < 1e-12);
    // Just out of reach of the edge: no contact.
    let s = (r + 1e-6) / 2f64.sqrt();
    assert!(b.contact([2.7 + s, 0.004, 0.9 + s], r).is_none());
    // Centre inside near the top: pushed out through the top.
    let (n, d) = b.contact([1.0, 0.004, 0.9 - 1e-4], r).unwrap();
    assert_eq!(n, [0.0, 0.0, 1.0]);
    assert!((d - (r + 1e-4)).abs() < 1e-12);
    // The ground.
    let g = Wall {
        shape: WallShape::PlaneZ { z_m: 0.0 },
        material: 1,
    };
    assert!(g.contact([5.0, 0.0, r + 1e-9], r).is_none());
    assert!((g.contact([5.0, 0.0, r - 1e-5], r).unwrap().1 - 1e-5).abs() < 1e-15);
}

#[test]
fn grain_rests_on_the_higher_roof_with_the_weight_overlap() {
    let walls = stepped_roof(8.0, 10.7, 12.5, 0.9, 1.8, 1);
    let mats = MaterialTable::zhao2016();
    let cfg = DemConfig {
        dt_s: 5e-6,
        gravity_m_s2: [0.0, 0.0, -9.81],
        domain: Domain {
            x_min: 0.0,
            x_max: 31.0,
            z_min: -0.1,
            z_max: 10.0,
            span_m: 0.011,
        },
        skin_m: 3e-4,
        skin_horizon_steps: 0,
        partial_rebuild_share: 0.0,
        contact: ContactModelSpec {
            cohesion: snowdrift::dem::CohesionKind::None,
            ..Default::default()
        },
        blowup: BlowupLimits::default(),
        implicit_damping: false,
    };
    let mut w = World::new(cfg, mats.clone(), walls, DemRng::new(1, 0)).unwrap();
    let r = 1.5e-3;
    w.add_particle([11.0, 0.005, 1.8 + r + 1e-4], r, 0).unwrap();
    w.run(20_000).unwrap();
    let m = w.particles.mass[0];
    let e_star = mats.pair(0, 1).e_star;
    // Hertz: m g = (4/3) E* sqrt(R) delta^1.5 with R* = r for a wall.
    let delta_ref = (m * 9.81 / (4.0 / 3.0 * e_star * r.sqrt())).powf(2.0 / 3.0);
    let delta = 1.8 + r - w.particles.pos[0][2];
    println!("grain on the higher roof: overlap {delta:.5e} m vs Hertz {delta_ref:.5e} m");
    assert!((delta / delta_ref - 1.0).abs() < 1e-3);
    assert!(w.particles.vel[0][2].abs() < 1e-6);
}
