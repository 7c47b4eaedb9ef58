//! OpenFOAM's results for the stepped roof, committed beside the benchmarks, stand as the peer a
//! steady air solve is judged against; they count only for the mesh they were computed on, so
//! they are found by its dimensions and read the way our own figures are.

use super::roof_flow::RoofFrame;
use crate::mesh::Grid;
use std::path::{Path, PathBuf};

/// Agreement with OpenFOAM required by the issue: 10 % (of the reattachment length; of U0 for
/// the u/U0 profiles).
pub const AGREEMENT: f64 = 0.10;

/// OpenFOAM's figures for one model on the same mesh (`benches/peers/openfoam/results`).
#[derive(Clone, Debug)]
pub struct PeerFigures {
    pub model: String,
    pub reattachment_xh: Option<f64>,
    pub separated: bool,
    pub bubble_start_xh: Option<f64>,
    pub min_u_mid: f64,
    pub mean_u_mid: f64,
    pub vortex_min_u: f64,
    pub vortex_at_xh: f64,
    /// (x/H, [(z/H, u/U0)]) from the profiles CSV.
    pub profiles: Vec<(f64, Vec<(f64, f64)>)>,
    pub source: PathBuf,
}

/// OpenFOAM's model name for ours (v1912 has no Kato-Launder variant).
pub fn openfoam_model(model: &str) -> Option<&'static str> {
    match model {
        "realizable_ke" => Some("realizableKE"),
        "standard_ke" => Some("kEpsilon"),
        "k_omega_sst" => Some("kOmegaSST"),
        _ => None,
    }
}

/// Committed OpenFOAM results for `model` whose mesh matches `grid` (same nx, nz, fluid cells
/// and windward wall), if any.
pub fn find_peer(dir: &Path, grid: &Grid, frame: &RoofFrame, model: &str) -> Option<PeerFigures> {
    let of = openfoam_model(model)?;
    let path = dir.join(format!("{of}.json"));
    let text = std::fs::read_to_string(&path).ok()?;
    let j: serde_json::Value = serde_json::from_str(&text).ok()?;
    let fluid = grid.solid.iter().filter(|s| !**s).count() as u64;
    let dims = j["grid"].as_array()?;
    let same = dims.first()?.as_u64()? == grid.nx() as u64
        && dims.get(1)?.as_u64()? == grid.nz() as u64
        && j["cells"].as_u64()? == fluid
        && (j["x_windward_m"].as_f64()? - frame.x_windward_m).abs() < 1e-9
        && (j["H_m"].as_f64()? - frame.h_m).abs() < 1e-9;
    if !same {
        return None;
    }
    let mut profiles: Vec<(f64, Vec<(f64, f64)>)> = Vec::new();
    let csv = dir.join(format!("{of}_profiles.csv"));
    if let Ok(t) = std::fs::read_to_string(&csv) {
        for line in t.lines().skip(1) {
            let v: Vec<f64> = line.split(',').filter_map(|x| x.parse().ok()).collect();
            if v.len() < 6 {
                continue;
            }
            let (xh, zh, u) = (v[0], v[1], v[5]);
            match profiles.last_mut() {
                Some((x, pts)) if (*x - xh).abs() < 1e-9 => pts.push((zh, u)),
                _ => profiles.push((xh, vec![(zh, u)])),
            }
        }
    }
    Some(PeerFigures {
        model: of.to_string(),
        reattachment_xh: j["reattachment_x_over_H"].as_f64(),
        separated: j["leading_edge_separation"].as_bool().unwrap_or(false),
        bubble_start_xh: j["bubble_start_x_over_H"].as_f64(),
        min_u_mid: j["min_u_over_U0_xH_1_2.5"].as_f64()?,
        mean_u_mid: j["mean_u_over_U0_xH_1_2.5"].as_f64()?,
        vortex_min_u: j["step_vortex_min_u_over_U0"].as_f64()?,
        vortex_at_xh: j["step_vortex_at_x_over_H"].as_f64()?,
        profiles,
        source: path,
    })
}

/// Largest |u/U0 ours - peer| over one profile, ours interpolated in z/H at the peer's points.
pub fn profile_difference(ours: &[(f64, f64)], peer: &[(f64, f64)]) -> f64 {
    let interp = |z: f64| {
        let j = ours.partition_point(|p| p.0 < z).clamp(1, ours.len() - 1);
        let (a, b) = (ours[j - 1], ours[j]);
        let t = ((z - a.0) / (b.0 - a.0)).clamp(0.0, 1.0);
        a.1 + t * (b.1 - a.1)
    };
    peer.iter()
        .filter(|p| p.1.is_finite())
        .map(|&(z, u)| (interp(z) - u).abs())
        .fold(0.0, f64::max)
}
