//! Charts are written as SVG (well-formed XML with one element per series) and PNG (right size,
//! not blank, text rendered with the embedded font).

use snowdrift::report::{
    canvas_size, plot_pixels, sample_at, series_colour_hex, write_field_map, write_line_chart,
    write_strip, FieldMap, LineChart, MarkedPoint, Progress, Series, SeriesKind, StripPlot,
};
use std::path::{Path, PathBuf};

fn out_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn count_tag(svg: &Path, tag: &str) -> usize {
    count_tag_coloured(svg, tag, None)
}

/// Elements named `tag`, optionally only those whose stroke or fill is `colour`.
fn count_tag_coloured(svg: &Path, tag: &str, colour: Option<&str>) -> usize {
    let text = std::fs::read_to_string(svg).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("SVG is well-formed XML");
    doc.descendants()
        .filter(|n| n.is_element() && n.tag_name().name() == tag)
        .filter(|n| match colour {
            None => true,
            Some(c) => n.attribute("stroke") == Some(c) || n.attribute("fill") == Some(c),
        })
        .count()
}

/// (width, height, number of distinct colours, fraction of non-white pixels).
fn png_stats(png: &Path) -> (u32, u32, usize, f64) {
    let decoder = png::Decoder::new(std::fs::File::open(png).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let ch = info.color_type.samples();
    let px = &buf[..info.buffer_size()];
    let mut colours = std::collections::HashSet::new();
    let mut non_white = 0usize;
    for p in px.chunks(ch) {
        colours.insert(p[..3].to_vec());
        if p[..3] != [255, 255, 255] {
            non_white += 1;
        }
    }
    let n = (info.width * info.height) as f64;
    (info.width, info.height, colours.len(), non_white as f64 / n)
}

#[test]
fn report_line_chart_series_and_marks() {
    let dir = out_dir("report_line");
    let x: Vec<f64> = (0..=60).map(|i| i as f64 * 0.05).collect();
    let mut chart = LineChart::new("s/S_d on the lower roof", "x/H", "s/S_d");
    chart.series.push(Series::new(
        "CFD-DEM",
        x.clone(),
        x.iter().map(|v| 0.6 + 0.3 * v).collect(),
        SeriesKind::Line,
    ));
    chart.series.push(Series::new(
        "EN 1991-1-3",
        x.clone(),
        x.iter().map(|v| 0.8 + 0.2 * v * v).collect(),
        SeriesKind::Line,
    ));
    chart.series.push(Series::new(
        "surface",
        vec![0.5, 1.5, 2.5],
        vec![0.9, 1.1, 1.4],
        SeriesKind::Points,
    ));
    chart.series.push(Series::new(
        "ASCE 7 (dashed)",
        vec![0.0, 3.0],
        vec![1.0, 1.0],
        SeriesKind::Dashed,
    ));
    chart.marks.push(MarkedPoint {
        x: 2.5,
        y: 1.35,
        label: "peak 1.35 at x/H 2.5".into(),
    });
    let w = write_line_chart(&chart, &dir.join("line")).unwrap();
    // Each Line series: its polyline plus its legend swatch, in its own colour.
    for i in 0..2 {
        let n = count_tag_coloured(&w.svg, "polyline", Some(&series_colour_hex(i)));
        println!("series {i}: {n} polylines");
        assert_eq!(n, 2);
    }
    // Points series: 3 markers + 1 legend marker in its colour; the mark is one more circle.
    let pts = count_tag_coloured(&w.svg, "circle", Some(&series_colour_hex(2)));
    assert_eq!(pts, 3 + 1);
    assert_eq!(count_tag(&w.svg, "circle"), 3 + 1 + 1);
    // Dashed series: many dashes (a 3-unit line at 8 px dashes) plus one legend swatch.
    let dashes = count_tag_coloured(&w.svg, "polyline", Some(&series_colour_hex(3)));
    println!("dashed series: {dashes} polylines");
    assert!(dashes > 20, "{dashes}");
    // The legend holds the four names and the mark label is written.
    let text = std::fs::read_to_string(&w.svg).unwrap();
    for name in [
        "CFD-DEM",
        "EN 1991-1-3",
        "surface",
        "ASCE 7 (dashed)",
        "peak 1.35",
    ] {
        assert!(text.contains(name), "{name} missing from SVG");
    }
    let (pw, ph, colours, ink) = png_stats(&w.png);
    println!("png {pw}x{ph}, {colours} colours, {:.3} ink", ink);
    assert_eq!((pw, ph), (900, 600));
    assert!(
        colours > 20,
        "antialiased text and several series give many colours"
    );
    assert!(ink > 0.01 && ink < 0.5, "ink fraction {ink}");
    // The title is rendered with the embedded font: the band above the plot has dark pixels
    // (no system font is consulted; an unregistered font would leave it blank or fail).
    let decoder = png::Decoder::new(std::fs::File::open(&w.png).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let ch = info.color_type.samples();
    let row = info.width as usize * ch;
    let dark_in_title = buf[..30 * row]
        .chunks(ch)
        .filter(|p| p[0] < 128 && p[1] < 128 && p[2] < 128)
        .count();
    println!("dark title pixels {dark_in_title}");
    assert!(dark_in_title > 200, "title text missing: {dark_in_title}");
}

#[test]
fn report_line_chart_rejects_ragged_series() {
    let mut chart = LineChart::new("bad", "x", "y");
    chart.series.push(Series::new(
        "a",
        vec![0.0, 1.0],
        vec![0.0],
        SeriesKind::Line,
    ));
    let e = write_line_chart(&chart, &out_dir("report_bad").join("bad")).unwrap_err();
    assert!(e.to_string().contains("2 x values and 1 y values"), "{e}");
}

#[test]
fn report_field_map_masked_grid() {
    let dir = out_dir("report_field");
    // Graded grid around a two-step block, H = 0.9 m.
    let h = 0.9;
    let mut xf = vec![0.0];
    while *xf.last().unwrap() < 8.0 * h {
        let x: f64 = *xf.last().unwrap();
        let dx = 0.02 + 0.08 * ((x - 3.0 * h).abs() / (3.0 * h)).min(1.0);
        xf.push(x + dx);
    }
    let mut zf = vec![0.0];
    while *zf.last().unwrap() < 4.0 * h {
        let z: f64 = *zf.last().unwrap();
        zf.push(z + 0.02 + 0.04 * z / (4.0 * h));
    }
    let (nx, nz) = (xf.len() - 1, zf.len() - 1);
    let mut values = vec![0.0; nx * nz];
    let mut solid = vec![false; nx * nz];
    for k in 0..nz {
        for i in 0..nx {
            let xc = 0.5 * (xf[i] + xf[i + 1]) / h - 2.0;
            let zc = 0.5 * (zf[k] + zf[k + 1]) / h;
            let c = i + nx * k;
            solid[c] = (0.0..3.0).contains(&xc) && zc < 1.0 || (3.0..5.0).contains(&xc) && zc < 2.0;
            values[c] =
                (zc / 4.0).powf(0.16) - 0.5 * (-((xc - 1.5).powi(2) + (zc - 1.3).powi(2))).exp();
        }
    }
    let mut map = FieldMap::new(&xf, &zf, &values, &solid);
    map.title = "u/U0 (synthetic)".into();
    map.x_label = "x/H".into();
    map.y_label = "z/H".into();
    map.bar_label = "u/U0".into();
    map.length_scale_m = h;
    map.range = Some((-0.4, 1.2));
    map.levels = 16;
    let w = write_field_map(&map, &dir.join("field")).unwrap();
    let rects = count_tag(&w.svg, "rect");
    let view = ((xf[0] / h, xf[nx] / h), (zf[0] / h, zf[nz] / h));
    let (plot_w, plot_h) = plot_pixels(&map, view);
    let raster = (plot_w / 2) as usize * (plot_h / 2) as usize;
    println!("grid {nx}x{nz}, plot {plot_w}x{plot_h} px, svg rects {rects}");
    // Merged runs of the raster: far fewer rectangles than raster squares, at least one per
    // raster row plus 16 bar bands.
    assert!(
        rects > (plot_h / 2) as usize + 16 && rects < raster / 4,
        "rects {rects}"
    );
    // Equal scales: the plot's pixel aspect is the view's, within a pixel's rounding.
    let aspect = (view.1 .1 - view.1 .0) / (view.0 .1 - view.0 .0);
    assert!(
        (plot_h as f64 / plot_w as f64 - aspect).abs() < 2.0 / plot_w as f64,
        "{plot_w}x{plot_h} for aspect {aspect}"
    );
    let (pw, ph, colours, _) = png_stats(&w.png);
    assert_eq!((pw, ph), canvas_size(&map, view));
    assert_eq!(pw, 1100);
    assert!(colours > 16, "16 bands, grey, text: {colours}");
    // The PNG holds the solid grey.
    let decoder = png::Decoder::new(std::fs::File::open(&w.png).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let ch = info.color_type.samples();
    let grey = buf[..info.buffer_size()]
        .chunks(ch)
        .filter(|p| p[..3] == [150, 150, 150])
        .count();
    println!("grey pixels {grey}");
    assert!(grey > 5000);

    // The interpolation: a field linear in x and z comes back exactly between fluid centres,
    // and a solid cell's value does not bleed into the air beside it.
    let lin: Vec<f64> = (0..nx * nz)
        .map(|c| {
            let (i, k) = (c % nx, c / nx);
            let (xc, zc) = (0.5 * (xf[i] + xf[i + 1]), 0.5 * (zf[k] + zf[k + 1]));
            if solid[c] {
                1e9
            } else {
                0.3 + 2.0 * xc - 0.7 * zc
            }
        })
        .collect();
    let lmap = FieldMap::new(&xf, &zf, &lin, &solid);
    let (x, z) = (6.5 * h, 3.1 * h);
    let v = sample_at(&lmap, x, z).unwrap();
    assert!((v - (0.3 + 2.0 * x - 0.7 * z)).abs() < 1e-9, "{v}");
    assert!(sample_at(&lmap, 2.0 * h + 1.5 * h, 0.5 * h).is_none());
    // Just above the lower roof (z = 1.0 H), where the cells below are solid.
    let above = sample_at(&lmap, 3.5 * h, 1.0 * h + 0.011).unwrap();
    assert!(above.abs() < 100.0, "{above}");

    // A NaN in a fluid cell is refused with the cell named.
    let mut bad = values.clone();
    let c = solid.iter().position(|s| !s).unwrap();
    bad[c] = f64::NAN;
    let mut map2 = FieldMap::new(&xf, &zf, &bad, &solid);
    map2.title = "bad".into();
    let e = write_field_map(&map2, &dir.join("bad")).unwrap_err();
    assert!(e.to_string().contains(&format!("fluid cell {c}")), "{e}");
}

#[test]
fn report_strip_plot() {
    let dir = out_dir("report_strip");
    let edges: Vec<f64> = (0..=30).map(|b| b as f64 * 0.1).collect();
    let times: Vec<f64> = (0..=10).map(|j| j as f64 * 0.1).collect();
    let values: Vec<Vec<f64>> = times
        .iter()
        .map(|t| {
            (0..30)
                .map(|b| {
                    let x = (b as f64 + 0.5) * 0.1;
                    (0.6 + 0.4 * (x / 3.0) * t).min(1.0)
                })
                .collect()
        })
        .collect();
    let plot = StripPlot {
        title: "s/s_max evolution".into(),
        x_label: "x/H".into(),
        y_label: "t (s)".into(),
        bar_label: "s/s_max".into(),
        x_edges: &edges,
        times: &times,
        values: &values,
        range: (0.0, 1.0),
        levels: 10,
        size: (900, 500),
    };
    let w = write_strip(&plot, &dir.join("strip")).unwrap();
    let rects = count_tag(&w.svg, "rect");
    println!("strip rects {rects}");
    // 11 x 30 cells + 10 colour-bar bands + backgrounds/frames.
    assert!((330 + 10..330 + 10 + 8).contains(&rects), "rects {rects}");
    let (pw, ph, colours, ink) = png_stats(&w.png);
    assert_eq!((pw, ph), (900, 500));
    assert!(colours > 10 && ink > 0.3, "{colours} colours, ink {ink}");
}

#[test]
fn report_progress_hidden_when_quiet() {
    let p = Progress::new(100, "steps", true);
    assert!(p.is_hidden());
    p.inc(40);
    p.inc(2);
    assert_eq!(p.position(), 42);
    p.finish();
    // Under `cargo test` stderr is captured, not a terminal: hidden even without quiet.
    let q = Progress::new(10, "steps", false);
    if !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        assert!(q.is_hidden());
    }
    // Asked visible: drawn to stderr only if it is a terminal (indicatif's own rule).
    let v = Progress::with_visibility(10, "steps", true);
    assert_eq!(
        v.is_hidden(),
        !std::io::IsTerminal::is_terminal(&std::io::stderr())
    );
    v.finish();
}

#[test]
fn report_field_map_from_grid_fig13_window() {
    use snowdrift::mesh::Grid;
    let h = 0.9;
    // Graded faces: 31 m x 10 m domain, fine near the building (x 8..12.5 m).
    let mut xf = vec![0.0];
    while *xf.last().unwrap() < 31.0 {
        let x: f64 = *xf.last().unwrap();
        let d = if (7.5..13.5).contains(&x) { 0.05 } else { 0.4 };
        xf.push((x + d).min(31.0));
    }
    let mut zf = vec![0.0];
    while *zf.last().unwrap() < 10.0 {
        let z: f64 = *zf.last().unwrap();
        zf.push((z + if z < 2.5 { 0.05 } else { 0.5 }).min(10.0));
    }
    let mut g = Grid::new(xf, zf, 0.011);
    g.mark_solid_box(8.0, 10.7, 0.0, 0.9);
    g.mark_solid_box(10.7, 12.5, 0.0, 1.8);
    let (nx, nz) = (g.nx(), g.nz());
    let u: Vec<f64> = (0..nx * nz)
        .map(|c| {
            let (i, k) = (c % nx, c / nx);
            (g.zc(k) / 0.9).max(1e-3).powf(0.16) * (1.0 - 0.6 * (-(g.xc(i) - 9.5).powi(2)).exp())
        })
        .collect();
    let mut map = FieldMap::from_grid(&g, &u);
    map.title = "u/U0 around the stepped roof (synthetic)".into();
    map.x_label = "x/H".into();
    map.y_label = "z/H".into();
    map.bar_label = "u/U0".into();
    map.length_scale_m = h;
    map.origin_m = (8.0, 0.0);
    map.view = Some(((-2.0, 8.0), (0.0, 4.0)));
    map.range = Some((-0.4, 1.2));
    map.levels = 16;
    // A snow surface over the lower roof, drawn over the field.
    map.surface = Some(vec![(8.0, 1.0), (9.0, 1.1), (10.7, 1.2)]);
    let w = write_field_map(&map, &out_dir("report_field_grid").join("u_over_u0")).unwrap();
    assert_eq!(
        count_tag_coloured(&w.svg, "polyline", Some("#FFFFFF")),
        1,
        "the surface: a white line (on a black edge)"
    );
    let (pw, ph, colours, _) = png_stats(&w.png);
    println!("grid {nx}x{nz}, png {pw}x{ph}, {colours} colours");
    assert_eq!((pw, ph), canvas_size(&map, ((-2.0, 8.0), (0.0, 4.0))));
    // The plotted x axis runs from -2 to 8 (x/H from the windward wall).
    let svg = std::fs::read_to_string(&w.svg).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let labels: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect();
    assert!(
        labels.iter().any(|l| l == "-2.0" || l == "-2")
            && labels.iter().any(|l| l == "8.0" || l == "8"),
        "x/H axis from -2 to 8: {labels:?}"
    );
}
