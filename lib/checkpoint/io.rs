//! Dataset and attribute helpers: every dataset carries a `units` attribute. Long integer arrays
//! (ids, indices) are chunked and deflated; floating-point arrays are stored contiguous, because
//! deflate shrinks particle states little and slows every write many times over
//! (`validation/benchmarks.md`, "Checkpoint writing").

use hdf5::types::VarLenUnicode;
use hdf5::{Group, H5Type, Result};
use std::str::FromStr;

/// Integer arrays longer than this are chunked and deflated; shorter ones stay contiguous.
const CHUNK_THRESHOLD: usize = 4096;
/// Elements per chunk of a deflated integer array (512 KiB of u64): small chunks cost a filter
/// call each.
const CHUNK_ELEMENTS: usize = 65_536;

fn write_1d<T: H5Type>(g: &Group, name: &str, data: &[T], units: &str) -> Result<()> {
    let builder = g.new_dataset_builder();
    let ds = if data.len() > CHUNK_THRESHOLD {
        builder
            .chunk(CHUNK_ELEMENTS.min(data.len()))
            .shuffle()
            .deflate(1)
            .with_data(data)
            .create(name)?
    } else {
        builder.with_data(data).create(name)?
    };
    write_attr_str(&ds, "units", units)
}

fn write_contiguous<T: H5Type>(g: &Group, name: &str, data: &[T], units: &str) -> Result<()> {
    let ds = g.new_dataset_builder().with_data(data).create(name)?;
    write_attr_str(&ds, "units", units)
}

pub fn write_f64(g: &Group, name: &str, data: &[f64], units: &str) -> Result<()> {
    write_contiguous(g, name, data, units)
}
pub fn write_u64(g: &Group, name: &str, data: &[u64], units: &str) -> Result<()> {
    write_1d(g, name, data, units)
}
pub fn write_i64(g: &Group, name: &str, data: &[i64], units: &str) -> Result<()> {
    write_1d(g, name, data, units)
}
pub fn write_u8(g: &Group, name: &str, data: &[u8], units: &str) -> Result<()> {
    write_1d(g, name, data, units)
}

pub fn read_f64(g: &Group, name: &str) -> Result<Vec<f64>> {
    g.dataset(name)?.read_raw::<f64>()
}
pub fn read_u64(g: &Group, name: &str) -> Result<Vec<u64>> {
    g.dataset(name)?.read_raw::<u64>()
}
pub fn read_i64(g: &Group, name: &str) -> Result<Vec<i64>> {
    g.dataset(name)?.read_raw::<i64>()
}
pub fn read_u8(g: &Group, name: &str) -> Result<Vec<u8>> {
    g.dataset(name)?.read_raw::<u8>()
}

pub fn write_attr_str(loc: &hdf5::Location, name: &str, value: &str) -> Result<()> {
    let v =
        VarLenUnicode::from_str(value).map_err(|e| hdf5::Error::from(e.to_string().as_str()))?;
    loc.new_attr::<VarLenUnicode>()
        .create(name)?
        .write_scalar(&v)
}
pub fn write_attr_u64(loc: &hdf5::Location, name: &str, value: u64) -> Result<()> {
    loc.new_attr::<u64>().create(name)?.write_scalar(&value)
}
pub fn write_attr_f64(loc: &hdf5::Location, name: &str, value: f64) -> Result<()> {
    loc.new_attr::<f64>().create(name)?.write_scalar(&value)
}
pub fn read_attr_str(loc: &hdf5::Location, name: &str) -> Result<String> {
    Ok(loc
        .attr(name)?
        .read_scalar::<VarLenUnicode>()?
        .as_str()
        .to_string())
}
pub fn read_attr_u64(loc: &hdf5::Location, name: &str) -> Result<u64> {
    loc.attr(name)?.read_scalar::<u64>()
}
pub fn read_attr_f64(loc: &hdf5::Location, name: &str) -> Result<f64> {
    loc.attr(name)?.read_scalar::<f64>()
}

/// An (n, 3) dataset of vectors, contiguous like every floating-point array.
pub fn write_v3(g: &Group, name: &str, data: &[[f64; 3]], units: &str) -> Result<()> {
    let flat: Vec<f64> = data.iter().flatten().copied().collect();
    let arr = ndarray::Array2::from_shape_vec((data.len(), 3), flat).expect("n x 3");
    let ds = g.new_dataset_builder().with_data(&arr).create(name)?;
    write_attr_str(&ds, "units", units)
}

pub fn read_v3(g: &Group, name: &str) -> Result<Vec<[f64; 3]>> {
    let ds = g.dataset(name)?;
    let shape = ds.shape();
    if shape.len() != 2 || shape[1] != 3 {
        return Err(format!("{name}: expected shape (n, 3), found {shape:?}")
            .as_str()
            .into());
    }
    let flat = ds.read_raw::<f64>()?;
    Ok(flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
}

pub fn write_u16(g: &Group, name: &str, data: &[u16], units: &str) -> Result<()> {
    write_1d(g, name, data, units)
}
pub fn write_u32(g: &Group, name: &str, data: &[u32], units: &str) -> Result<()> {
    write_1d(g, name, data, units)
}
pub fn read_u16(g: &Group, name: &str) -> Result<Vec<u16>> {
    g.dataset(name)?.read_raw::<u16>()
}
pub fn read_u32(g: &Group, name: &str) -> Result<Vec<u32>> {
    g.dataset(name)?.read_raw::<u32>()
}
