//! Lid-driven cavity at Re 100 and 1000 on 129x129 cells against Ghia, Ghia & Shin (1982),
//! Tables I and II: max |error| <= 0.02 U_lid on both centrelines.

use snowdrift::cfd::{
    BoundaryConditions, CfdSolver, Coupling, Fluid, Laminar, Settings, SideBc, Turbulence,
};
use snowdrift::mesh::Grid;
use snowdrift::validation::ladder::{record, Rung};

fn read_csv(name: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let path = format!("{}/data/reference/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut lines = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.trim().parse::<f64>().unwrap())
                .collect()
        })
        .collect();
    (header, rows)
}

/// Linear interpolation through (pos, val) pairs sorted by pos.
fn interp(pts: &[(f64, f64)], x: f64) -> f64 {
    for w in pts.windows(2) {
        if x >= w[0].0 && x <= w[1].0 {
            let t = (x - w[0].0) / (w[1].0 - w[0].0);
            return w[0].1 + t * (w[1].1 - w[0].1);
        }
    }
    panic!("{x} outside the profile");
}

fn cavity(re: f64, col: &str) -> (f64, f64) {
    let n = 129;
    let grid = Grid::uniform(n, n, 1.0, 1.0, 1.0);
    let bc = BoundaryConditions {
        west: SideBc::wall(),
        east: SideBc::wall(),
        south: SideBc::wall(),
        north: SideBc::Wall {
            tangential_velocity: 1.0,
        },
    };
    let fluid = Fluid {
        rho: 1.0,
        nu: 1.0 / re,
    };
    let settings = Settings {
        coupling: Coupling::Simplec,
        relax_u: 0.95,
        p_tol_steady: 1e-3,
        tol: 1e-6,
        max_iter: 4000,
        ..Settings::default()
    };
    let mut sv = CfdSolver::new(
        grid.clone(),
        bc,
        fluid,
        Turbulence::Laminar(Laminar),
        settings,
    )
    .unwrap();
    let mut s = sv.initial_state();
    let rep = sv.solve_steady(&mut s).unwrap();
    let last = rep.history.last().unwrap();
    println!(
        "Re {re}: {} iterations, converged {}, {:.2} s ({:.2} ms/iteration), mass {:.2e} u {:.2e} w {:.2e}",
        rep.iterations,
        rep.converged,
        rep.seconds,
        1e3 * rep.seconds / rep.iterations as f64,
        last.mass,
        last.u,
        last.w
    );
    assert!(rep.converged, "cavity Re {re} did not converge");
    // u on the vertical centreline x = 0.5 (cell column 64 has its centre there).
    let ic = n / 2;
    let mut up = vec![(0.0, 0.0)];
    for k in 0..n {
        up.push((grid.zc(k), s.cell_velocity(ic, k).0));
    }
    up.push((1.0, 1.0));
    let mut wp = vec![(0.0, 0.0)];
    for i in 0..n {
        wp.push((grid.xc(i), s.cell_velocity(i, ic).1));
    }
    wp.push((1.0, 0.0));
    let (h, rows) = read_csv("ghia1982_cavity_u_vertical_centerline.csv");
    let j = h.iter().position(|c| c == &format!("u_{col}")).unwrap();
    let eu = rows
        .iter()
        .map(|r| (interp(&up, r[0]) - r[j]).abs())
        .fold(0.0, f64::max);
    let (h, rows) = read_csv("ghia1982_cavity_v_horizontal_centerline.csv");
    let j = h.iter().position(|c| c == &format!("v_{col}")).unwrap();
    let ew = rows
        .iter()
        .map(|r| (interp(&wp, r[0]) - r[j]).abs())
        .fold(0.0, f64::max);
    println!("Re {re}: max |u - Ghia| = {eu:.4}, max |v - Ghia| = {ew:.4} (limit 0.02)");
    for (c, e) in [("u", eu), ("v", ew)] {
        let _ = record(&Rung::new(
            2,
            "cfd_cavity",
            &format!("lid-driven cavity Re {re}: max |{c} - Ghia| / lid speed"),
            e,
            0.0,
            0.02,
            "Ghia, Ghia & Shin 1982 (data/reference)",
        ));
    }
    (eu, ew)
}

#[test]
fn cavity_re100_matches_ghia() {
    let (eu, ew) = cavity(100.0, "Re100");
    assert!(eu <= 0.02 && ew <= 0.02);
}

#[test]
fn cavity_re1000_matches_ghia() {
    let (eu, ew) = cavity(1000.0, "Re1000");
    assert!(eu <= 0.02 && ew <= 0.02);
}
