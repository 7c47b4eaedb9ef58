//! What a scene viewer reads from a snapshot (docs/design.md §5: "write an XDMF sidecar so ParaView reads
//! them"): a `/view` group whose datasets have exactly the shapes the sidecar states, and the
//! sidecar `snap-<n>.xmf` itself, holding two grids: the air on the 2D mesh (the mesh stage's
//! [`crate::mesh::write_xdmf`], reused, plus the cell-centred air velocity and the time) and the
//! particles as a Polyvertex with their diameter and velocity.
//!
//! Frame: the mesh is a 2DRectMesh, which ParaView lays in its X-Y plane (x -> X, height z -> Y).
//! The particles are written in the same frame, (X, Y, Z) = (x, z, -y): a rotation by 90 degrees
//! about x (so still right-handed), which puts each grain over the air cell it sits in. Velocities
//! are rotated alike.

use super::io::write_attr_str;
use super::{CheckpointWriter, Result};
use crate::cfd::FlowState;
use crate::mesh::{self, Grid};
use hdf5::Group;
use std::path::{Path, PathBuf};

pub const VIEW_GROUP: &str = "view";

/// Cell fields of `/fluid` copied to `/view` with shape (nz, nx): (name in /view, source, units).
const CELL_FIELDS: [(&str, &str); 5] = [
    ("alpha_f", "1"),
    ("p", "Pa"),
    ("k", "m^2/s^2"),
    ("epsilon", "m^2/s^3"),
    ("nu_t", "m^2/s"),
];

/// The particle arrays the viewer shows (SI units, simulation frame x, y, z).
#[derive(Clone, Copy, Debug)]
pub struct ParticleView<'a> {
    pub pos: &'a [[f64; 3]],
    pub vel: &'a [[f64; 3]],
    pub radius: &'a [f64],
}

/// Simulation frame (x, y, z) -> viewer frame (x, z, -y).
#[inline]
pub fn to_view_frame(v: [f64; 3]) -> [f64; 3] {
    [v[0], v[2], -v[1]]
}

fn dataset<D: ndarray::Dimension>(
    g: &Group,
    name: &str,
    arr: &ndarray::Array<f64, D>,
    units: &str,
) -> hdf5::Result<()> {
    // contiguous, as every floating-point array of the file (checkpoint::io says why)
    let ds = g.new_dataset_builder().with_data(arr).create(name)?;
    write_attr_str(&ds, "units", units)
}

/// Write `/view`: particle positions, velocities (n, 3) and diameters (n) in the viewer frame;
/// the cell fields (nz, nx) and the cell-centred air velocity (nz, nx, 3).
pub fn save_view(
    w: &CheckpointWriter,
    grid: &Grid,
    flow: &FlowState,
    particles: &ParticleView,
) -> Result<()> {
    (|| -> hdf5::Result<()> {
        let g = w.root().create_group(VIEW_GROUP)?;
        write_attr_str(
            &g,
            "frame",
            "viewer frame (X, Y, Z) = (x, z, -y) of the simulation; the mesh lies in X-Y",
        )?;
        let n = particles.pos.len();
        let rows = |src: &[[f64; 3]]| {
            let flat: Vec<f64> = src.iter().flat_map(|&v| to_view_frame(v)).collect();
            ndarray::Array2::from_shape_vec((n, 3), flat).expect("n x 3")
        };
        dataset(&g, "particle_position", &rows(particles.pos), "m")?;
        dataset(&g, "particle_velocity", &rows(particles.vel), "m/s")?;
        let d = ndarray::Array1::from_iter(particles.radius.iter().map(|r| 2.0 * r));
        dataset(&g, "particle_diameter", &d, "m")?;
        let (nx, nz) = (grid.nx(), grid.nz());
        for (name, units) in CELL_FIELDS {
            let src = match name {
                "alpha_f" => &flow.alpha_f,
                "p" => &flow.p,
                "k" => &flow.k,
                "epsilon" => &flow.eps,
                _ => &flow.nu_t,
            };
            let arr = ndarray::Array2::from_shape_vec((nz, nx), src.clone())
                .map_err(|e| hdf5::Error::from(format!("/fluid/{name}: {e}").as_str()))?;
            dataset(&g, name, &arr, units)?;
        }
        let mut vel = ndarray::Array3::<f64>::zeros((nz, nx, 3));
        for k in 0..nz {
            for i in 0..nx {
                if grid.is_solid(i, k) {
                    continue;
                }
                let (uc, wc) = flow.cell_velocity(i, k);
                vel[[k, i, 0]] = uc;
                vel[[k, i, 1]] = wc;
            }
        }
        dataset(
            &g,
            "air_velocity",
            &vel,
            "m/s (cell-centred mean of the face velocities, viewer frame)",
        )
    })()
    .map_err(|e| w.err(e))
}

fn missing_anchor(what: &str) -> std::io::Error {
    std::io::Error::other(format!(
        "mesh::write_xdmf output has no {what}; cannot add the particles to the sidecar"
    ))
}

/// Write `<h5 without extension>.xmf` for a snapshot holding `/mesh` and `/view` (see
/// [`save_view`]) with `n_particles` particles at simulated time `time_s` \[s\].
pub fn write_snapshot_xdmf(
    h5: &Path,
    grid: &Grid,
    n_particles: usize,
    time_s: f64,
) -> std::io::Result<PathBuf> {
    let fields: Vec<(String, String)> = CELL_FIELDS
        .iter()
        .map(|(name, _)| (name.to_string(), format!("/{VIEW_GROUP}/{name}")))
        .collect();
    let refs: Vec<(&str, &str)> = fields
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    // the mesh and its cell fields exactly as the mesh stage writes them, then spliced
    let out = mesh::write_xdmf(h5, grid, &refs)?;
    let mut xml = std::fs::read_to_string(&out)?;
    let file = h5
        .file_name()
        .and_then(|s| s.to_str())
        .ok_or_else(|| std::io::Error::other(format!("{}: no file name", h5.display())))?;
    let (nx, nz) = (grid.nx(), grid.nz());
    let time = format!("      <Time Value=\"{time_s:.9e}\"/>\n");

    let topo = xml
        .find("      <Topology")
        .ok_or_else(|| missing_anchor("Topology"))?;
    xml.insert_str(topo, &time);
    let close = xml
        .find("    </Grid>")
        .ok_or_else(|| missing_anchor("</Grid>"))?;
    xml.insert_str(
        close,
        &format!(
            "      <Attribute Name=\"air_velocity\" AttributeType=\"Vector\" Center=\"Cell\">\n        <DataItem Dimensions=\"{nz} {nx} 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{file}:/{VIEW_GROUP}/air_velocity</DataItem>\n      </Attribute>\n"
        ),
    );
    if n_particles > 0 {
        let n = n_particles;
        let item = |dims: &str, name: &str| {
            format!("<DataItem Dimensions=\"{dims}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{file}:/{VIEW_GROUP}/{name}</DataItem>")
        };
        let grid_xml = format!(
            "    <Grid Name=\"particles\" GridType=\"Uniform\">\n{time}      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{n}\" NodesPerElement=\"1\"/>\n      <Geometry GeometryType=\"XYZ\">\n        {}\n      </Geometry>\n      <Attribute Name=\"diameter\" AttributeType=\"Scalar\" Center=\"Node\">\n        {}\n      </Attribute>\n      <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n        {}\n      </Attribute>\n    </Grid>\n",
            item(&format!("{n} 3"), "particle_position"),
            item(&n.to_string(), "particle_diameter"),
            item(&format!("{n} 3"), "particle_velocity"),
        );
        let dom = xml
            .find("  </Domain>")
            .ok_or_else(|| missing_anchor("</Domain>"))?;
        xml.insert_str(dom, &grid_xml);
    }
    let tmp = out.with_extension("xmf.tmp");
    std::fs::write(&tmp, xml)?;
    std::fs::rename(&tmp, &out)?;
    Ok(out)
}

/// The file ParaView opens to play a run: `snapshots.xdmf` in the run folder.
pub const SERIES_XDMF: &str = "snapshots.xdmf";

/// Write `dir/snapshots.xdmf`: a temporal collection with one step per snapshot `prefix-*.h5`
/// whose sidecar exists, each step the sidecar's grids (mesh fields and particles) as a spatial
/// collection at the sidecar's time. Rewritten whole after each snapshot, so it always lists
/// exactly the snapshots on disk.
pub fn write_series_xdmf(dir: &Path, prefix: &str) -> std::io::Result<PathBuf> {
    let mut steps = String::new();
    for (_, h5) in crate::checkpoint::numbered(dir, prefix) {
        let Ok(xml) = std::fs::read_to_string(h5.with_extension("xmf")) else {
            continue;
        };
        let (Some(a), Some(b)) = (xml.find("<Domain>"), xml.rfind("</Domain>")) else {
            continue;
        };
        let inner = &xml[a + "<Domain>".len()..b];
        let time = inner
            .split("<Time Value=\"")
            .nth(1)
            .and_then(|t| t.split('"').next())
            .unwrap_or("0");
        let grids: String = inner
            .lines()
            .filter(|l| !l.trim_start().starts_with("<Time ") && !l.trim().is_empty())
            .map(|l| format!("    {l}\n"))
            .collect();
        let name = h5.file_stem().and_then(|s| s.to_str()).unwrap_or(prefix);
        steps.push_str(&format!(
            "      <Grid Name=\"{name}\" GridType=\"Collection\" CollectionType=\"Spatial\">\n        <Time Value=\"{time}\"/>\n{grids}      </Grid>\n"
        ));
    }
    let xml = format!(
        "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"2.0\">\n  <Domain>\n    <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n{steps}    </Grid>\n  </Domain>\n</Xdmf>\n"
    );
    let out = dir.join(SERIES_XDMF);
    let tmp = dir.join(format!("{SERIES_XDMF}.tmp"));
    std::fs::write(&tmp, xml)?;
    std::fs::rename(&tmp, &out)?;
    Ok(out)
}
