//! `/rng/dispersion`: the discrete random walk's generator and eddy state
//! ([`crate::coupling::dispersion::DrwSnapshot`]), so that a resumed run draws the same
//! fluctuations and holds each eddy for the same time left.

use super::io::*;
use super::{CheckpointError, CheckpointReader, CheckpointWriter, Result};
use crate::coupling::dispersion::DrwSnapshot;

pub const DISPERSION_GROUP: &str = "rng/dispersion";

pub fn save_dispersion(w: &CheckpointWriter, s: &DrwSnapshot) -> Result<()> {
    (|| -> hdf5::Result<()> {
        let rng = match w.root().group("rng") {
            Ok(g) => g,
            Err(_) => w.root().create_group("rng")?,
        };
        let g = rng.create_group("dispersion")?;
        write_attr_str(
            &g,
            "generator",
            "ChaCha8Rng::seed_from_u64(seed), one stream per particle (stream = particle id)",
        )?;
        write_u8(
            &g,
            "seed_u64_le",
            &s.seed.to_le_bytes(),
            "seed, little endian",
        )?;
        write_u64(&g, "stream", &s.stream, "particle id")?;
        let hi: Vec<u64> = s.word_pos.iter().map(|w| (w >> 64) as u64).collect();
        let lo: Vec<u64> = s.word_pos.iter().map(|&w| w as u64).collect();
        write_u64(
            &g,
            "word_pos_hi",
            &hi,
            "ChaCha8 word position, high 64 bits",
        )?;
        write_u64(&g, "word_pos_lo", &lo, "ChaCha8 word position, low 64 bits")?;
        let n = s.stream.len();
        let fl: Vec<[f64; 3]> = (0..n)
            .map(|p| [s.fluct[0][p], s.fluct[1][p], s.fluct[2][p]])
            .collect();
        write_v3(
            &g,
            "fluctuation",
            &fl,
            "m/s (x, y, z), held for the current eddy",
        )?;
        write_f64(&g, "time_left", &s.time_left, "s left in the current eddy")
    })()
    .map_err(|e| w.err(e))
}

pub fn restore_dispersion(r: &CheckpointReader) -> Result<DrwSnapshot> {
    let g = r.group(DISPERSION_GROUP).map_err(|_| {
        r.missing(
            "/rng/dispersion",
            "the scene turns turbulent dispersion on but the file holds no random-walk state",
        )
    })?;
    (|| -> hdf5::Result<DrwSnapshot> {
        let seed_b = read_u8(&g, "seed_u64_le")?;
        let seed = u64::from_le_bytes(
            seed_b
                .as_slice()
                .try_into()
                .map_err(|_| hdf5::Error::from("seed_u64_le must hold 8 bytes"))?,
        );
        let stream = read_u64(&g, "stream")?;
        let hi = read_u64(&g, "word_pos_hi")?;
        let lo = read_u64(&g, "word_pos_lo")?;
        let fl = read_v3(&g, "fluctuation")?;
        let time_left = read_f64(&g, "time_left")?;
        let n = stream.len();
        if [hi.len(), lo.len(), fl.len(), time_left.len()]
            .iter()
            .any(|&m| m != n)
        {
            return Err(hdf5::Error::from(
                format!("arrays differ in length from stream ({n})").as_str(),
            ));
        }
        Ok(DrwSnapshot {
            seed,
            stream,
            word_pos: hi
                .iter()
                .zip(&lo)
                .map(|(&h, &l)| ((h as u128) << 64) | l as u128)
                .collect(),
            fluct: [
                fl.iter().map(|v| v[0]).collect(),
                fl.iter().map(|v| v[1]).collect(),
                fl.iter().map(|v| v[2]).collect(),
            ],
            time_left,
        })
    })()
    .map_err(|e| CheckpointError::Missing {
        file: r.path.clone(),
        item: "/rng/dispersion".into(),
        reason: e.to_string(),
    })
}
