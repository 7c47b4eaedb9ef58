//! profile.csv, the Fig. 9-style chart (s/S_d against x/H with the code shapes) and the
//! evolution strip (s/s_max over x/H and t).

use super::codes::CodeShape;
use super::depth::DepthProfile;
use super::load::{load_dem_kn_m2, load_real_kn_m2};
use super::metrics::ProfileMetrics;
use super::ProfileError;
use crate::report::{self, LineChart, MarkedPoint, Series, SeriesKind, StripPlot, Written};
use std::io::Write;
use std::path::Path;

/// Write profile.csv: one row per bin. Loads: `load_dem` with the DEM particle density
/// `rho_p_kg_m3` and the bed's phi; `load_real` for real snow of bulk density
/// `rho_snow_kg_m3`.
pub fn write_profile_csv(
    p: &DepthProfile,
    s_d_m: f64,
    rho_p_kg_m3: f64,
    rho_snow_kg_m3: f64,
    path: &Path,
) -> Result<(), ProfileError> {
    let io = |e: std::io::Error| ProfileError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).map_err(io)?);
    writeln!(
        f,
        "# depth profile: measure 1 s = bin particle volume / (bin width {:.6} m * W {:.6} m * phi {:.4}); surface = median over ~1-diameter sub-columns of the top particle top, minus z_roof; S_d = {:.6} m; load_dem = s phi rho_p g (rho_p {} kg/m^3); load_real = s rho_snow g (rho_snow {} kg/m^3)",
        p.bin_width_m, p.strip.span_m, p.options.solid_fraction, s_d_m, rho_p_kg_m3, rho_snow_kg_m3
    )
    .map_err(io)?;
    // The comment line above the header is not CSV; the rows are.
    let mut w = csv::Writer::from_writer(f);
    let cerr = |e: csv::Error| ProfileError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    w.write_record([
        "x_m",
        "x_over_h",
        "s_m",
        "s_over_sd",
        "surface_m",
        "load_dem_kn_m2",
        "load_real_kn_m2",
        "count",
    ])
    .map_err(cerr)?;
    let xh = p.x_over_h();
    for b in 0..p.s_volume_m.len() {
        let s = p.s_volume_m[b];
        w.write_record([
            format!("{:.6}", p.x_centres_m[b]),
            format!("{:.6}", xh[b]),
            format!("{s:.6}"),
            format!("{:.6}", s / s_d_m),
            format!("{:.6}", p.s_surface_m[b]),
            format!(
                "{:.6e}",
                load_dem_kn_m2(s, p.options.solid_fraction, rho_p_kg_m3)
            ),
            format!("{:.6e}", load_real_kn_m2(s, rho_snow_kg_m3)),
            p.count[b].to_string(),
        ])
        .map_err(cerr)?;
    }
    w.flush().map_err(io)
}

/// Fig. 9: s/S_d (volume measure) and surface/S_d against x/H, the code shapes as dashed
/// lines, the peak marked.
pub fn plot_profile(
    p: &DepthProfile,
    s_d_m: f64,
    codes: &[CodeShape],
    metrics: Option<&ProfileMetrics>,
    stem: &Path,
) -> Result<Written, ProfileError> {
    let xh = p.x_over_h();
    let mut chart = LineChart::new(
        "Snow depth on the lower roof",
        "x/H",
        "s/S_d  (codes: roof load / ground load)",
    );
    chart.series.push(Series::new(
        "CFD-DEM, volume measure",
        xh.clone(),
        p.s_over_sd(s_d_m),
        SeriesKind::Line,
    ));
    chart.series.push(Series::new(
        "CFD-DEM, surface height",
        xh,
        p.s_surface_m.iter().map(|s| s / s_d_m).collect(),
        SeriesKind::Points,
    ));
    for c in codes {
        chart.series.push(Series::new(
            &c.name,
            c.x_over_h.clone(),
            c.mu.clone(),
            SeriesKind::Dashed,
        ));
    }
    let l_over_h = p.strip.length_m / p.strip.h_m;
    chart.x_range = Some((0.0, l_over_h));
    if let Some(m) = metrics {
        chart.marks.push(MarkedPoint {
            x: m.peak_x_over_h,
            y: m.peak_s_over_sd,
            label: format!("peak {:.2} at x/H {:.2}", m.peak_s_over_sd, m.peak_x_over_h),
        });
    }
    report::write_line_chart(&chart, stem).map_err(|e| ProfileError::Io {
        path: stem.display().to_string(),
        message: e.to_string(),
    })
}

/// Evolution strip of s/s_max over x/H and t from the metrics' time series.
pub fn plot_evolution(
    p: &DepthProfile,
    m: &ProfileMetrics,
    stem: &Path,
) -> Result<Written, ProfileError> {
    let edges: Vec<f64> = p
        .x_edges_m
        .iter()
        .map(|x| (x - p.strip.x0_m) / p.strip.h_m)
        .collect();
    let title = match m.stable.t_stable_s {
        Some(t) => format!("s/s_max evolution (stable from t = {t:.2} s)"),
        None => "s/s_max evolution (no stable state detected)".to_string(),
    };
    let plot = StripPlot {
        title,
        x_label: "x/H".into(),
        y_label: "t (s)".into(),
        bar_label: "s/s_max".into(),
        x_edges: &edges,
        times: &m.evolution_times_s,
        values: &m.evolution_s_over_smax,
        range: (0.0, 1.0),
        levels: 10,
        size: (900, 520),
    };
    report::write_strip(&plot, stem).map_err(|e| ProfileError::Io {
        path: stem.display().to_string(),
        message: e.to_string(),
    })
}
