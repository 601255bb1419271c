//! The on-disk label cache: one file per object, `<object id>-<key>.bin`, where the key is a
//! SHA-256 over the mesh geometry, every label parameter and the format version, so a
//! changed mesh or grid re-annotates instead of reading stale labels.
//!
//! # Format (little endian)
//! `b"BPGLABEL"`, format version (u32), then the grid: points, views, angles, depths,
//! friction levels (u32 each), the depths and friction levels (f64 each), max width and
//! point spacing (f64), max points (u32), sample seed (u64); then the payload's raw and
//! compressed lengths (u64 each) and its SHA-256 (32 bytes); then the payload, lz4 block
//! compressed: points (3 f32 each), levels (u8 per candidate), widths (u8 per candidate).
//! Most candidates are invalid zeros, which lz4 shrinks several-fold at gigabytes a second.
//! A file that does not parse, does not match its checksum or holds other parameters is a
//! [`CacheError`]; [`load_or_annotate`] then annotates afresh and overwrites it.

use std::path::{Path, PathBuf};

use indicatif::ProgressBar;
use nalgebra::Point3;
use sha2::{Digest, Sha256};

use super::AnnotateError;
use super::grid::{LabelParams, ObjectLabels};
use super::object::annotate_object;
use crate::atomic_file::write_bytes;
use crate::geometry::TriMesh;

/// First eight bytes of every label cache file.
pub const MAGIC: &[u8; 8] = b"BPGLABEL";
/// Version of the label file layout this build reads and writes.
pub const FORMAT_VERSION: u32 = 1;
/// Bounds that keep a corrupt header from asking for absurd allocations.
const MAX_POINTS: usize = 1_000_000;
const MAX_RAW_BYTES: u64 = 1 << 34;

/// Why a label cache file could not be used (the labels are then annotated afresh).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CacheError {
    /// The file could not be read or written.
    #[error("{path}: {error}")]
    Io {
        /// The cache file.
        path: PathBuf,
        /// The operating system's error.
        error: std::io::Error,
    },
    /// The file does not start with [`MAGIC`].
    #[error("{path}: not a binpick label file (bad magic)")]
    Magic {
        /// The cache file.
        path: PathBuf,
    },
    /// The file was written in another layout version.
    #[error("{path}: label format version {found}, this build reads {FORMAT_VERSION}")]
    Version {
        /// The cache file.
        path: PathBuf,
        /// The version it holds.
        found: u32,
    },
    /// The file is truncated, fails its checksum or holds impossible counts.
    #[error("{path}: truncated or corrupt: {reason}")]
    Corrupt {
        /// The cache file.
        path: PathBuf,
        /// What does not parse.
        reason: String,
    },
    /// The file holds labels made with another grid or friction levels.
    #[error("{path}: labels were made with other parameters ({reason})")]
    Params {
        /// The cache file.
        path: PathBuf,
        /// Which parameter differs.
        reason: String,
    },
}

/// Where labels came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoadedFrom {
    /// Read from the cache file.
    Cache,
    /// Annotated now (no cache file, or the old one was unreadable: the reason is logged).
    Computed,
}

/// The cache key of `mesh` labelled with `params`: hex SHA-256 (first 16 bytes).
pub fn cache_key(mesh: &TriMesh, params: &LabelParams) -> String {
    let mut h = Sha256::new();
    h.update(MAGIC);
    h.update(FORMAT_VERSION.to_le_bytes());
    h.update((mesh.vertices.len() as u64).to_le_bytes());
    for v in &mesh.vertices {
        for c in v.iter() {
            h.update(c.to_le_bytes());
        }
    }
    h.update((mesh.triangles.len() as u64).to_le_bytes());
    for t in &mesh.triangles {
        for i in t {
            h.update(i.to_le_bytes());
        }
    }
    h.update(header_bytes(params, 0));
    h.finalize()[..16].iter().map(|b| format!("{b:02x}")).collect()
}

/// `dir/<id>-<key>.bin`.
pub fn cache_path(dir: &Path, id: &str, mesh: &TriMesh, params: &LabelParams) -> PathBuf {
    dir.join(format!("{id}-{}.bin", cache_key(mesh, params)))
}

/// The grid part of the header.
fn header_bytes(p: &LabelParams, points: usize) -> Vec<u8> {
    let mut b = Vec::new();
    for n in [points, p.views, p.angles, p.depths.len(), p.friction.len()] {
        b.extend((n as u32).to_le_bytes());
    }
    for x in p.depths.iter().chain(&p.friction).chain([&p.max_width, &p.point_spacing]) {
        b.extend(x.to_le_bytes());
    }
    b.extend((p.max_points as u32).to_le_bytes());
    b.extend(p.seed.to_le_bytes());
    b
}

/// Writes `labels` to `path` whole or not at all.
pub fn write_labels(path: &Path, labels: &ObjectLabels) -> Result<(), AnnotateError> {
    let mut raw = Vec::with_capacity(labels.points.len() * 12 + labels.levels.len() * 2);
    for p in &labels.points {
        for c in p.iter() {
            raw.extend(c.to_le_bytes());
        }
    }
    raw.extend(&labels.levels);
    raw.extend(&labels.widths);
    let compressed = lz4_flex::block::compress(&raw);
    let mut file = Vec::with_capacity(compressed.len() + 256);
    file.extend(MAGIC);
    file.extend(FORMAT_VERSION.to_le_bytes());
    file.extend(header_bytes(&labels.params, labels.points.len()));
    file.extend((raw.len() as u64).to_le_bytes());
    file.extend((compressed.len() as u64).to_le_bytes());
    file.extend(Sha256::digest(&raw));
    file.extend(&compressed);
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|error| AnnotateError::Io { path: dir.into(), error })?;
    }
    write_bytes(path, &file)?;
    Ok(())
}

/// A cursor over the file's bytes that reports running out as corruption.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
    path: &'a Path,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], CacheError> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len()).ok_or_else(|| CacheError::Corrupt {
            path: self.path.into(),
            reason: format!("ends inside the {what} at byte {} of {}", self.at, self.bytes.len()),
        })?;
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }
    fn u32(&mut self, what: &str) -> Result<u32, CacheError> {
        Ok(u32::from_le_bytes(self.take(4, what)?.try_into().unwrap_or_default()))
    }
    fn u64(&mut self, what: &str) -> Result<u64, CacheError> {
        Ok(u64::from_le_bytes(self.take(8, what)?.try_into().unwrap_or_default()))
    }
    fn f64(&mut self, what: &str) -> Result<f64, CacheError> {
        Ok(f64::from_le_bytes(self.take(8, what)?.try_into().unwrap_or_default()))
    }
}

/// Reads a label file, checking its structure, lengths and checksum.
pub fn read_labels(path: &Path) -> Result<ObjectLabels, CacheError> {
    let bytes = std::fs::read(path).map_err(|error| CacheError::Io { path: path.into(), error })?;
    let corrupt = |reason: String| CacheError::Corrupt { path: path.into(), reason };
    let mut r = Reader { bytes: &bytes, at: 0, path };
    if r.take(8, "magic").ok() != Some(MAGIC.as_slice()) {
        return Err(CacheError::Magic { path: path.into() });
    }
    let version = r.u32("version")?;
    if version != FORMAT_VERSION {
        return Err(CacheError::Version { path: path.into(), found: version });
    }
    let [points, views, angles, depths, levels] = [(); 5].map(|_| r.u32("header").map(|n| n as usize));
    let (points, views, angles, depths, levels) = (points?, views?, angles?, depths?, levels?);
    if points > MAX_POINTS || views > 100_000 || angles > 10_000 || depths > 1000 || levels > 254 {
        return Err(corrupt(format!("implausible grid {points} x {views} x {angles} x {depths}, {levels} levels")));
    }
    let depth_values = (0..depths).map(|_| r.f64("depths")).collect::<Result<Vec<_>, _>>()?;
    let friction = (0..levels).map(|_| r.f64("friction levels")).collect::<Result<Vec<_>, _>>()?;
    let params = LabelParams {
        max_width: r.f64("max width")?,
        point_spacing: r.f64("point spacing")?,
        max_points: r.u32("max points")? as usize,
        seed: r.u64("seed")?,
        views,
        angles,
        depths: depth_values,
        friction,
    };
    let candidates = (points as u64) * (params.per_point() as u64);
    let expected_raw = points as u64 * 12 + 2 * candidates;
    let (raw_len, compressed_len) = (r.u64("payload length")?, r.u64("payload length")?);
    if raw_len != expected_raw || raw_len > MAX_RAW_BYTES {
        return Err(corrupt(format!("payload of {raw_len} bytes, the grid needs {expected_raw}")));
    }
    let checksum = r.take(32, "checksum")?.to_vec();
    let compressed = r.take(compressed_len.try_into().unwrap_or(usize::MAX), "payload")?;
    if r.at != bytes.len() {
        return Err(corrupt(format!("{} bytes after the payload", bytes.len() - r.at)));
    }
    let mut raw = vec![0u8; raw_len as usize];
    let n = lz4_flex::block::decompress_into(compressed, &mut raw).map_err(|e| corrupt(format!("lz4: {e}")))?;
    if n != raw.len() {
        return Err(corrupt(format!("payload decompresses to {n} bytes, expected {}", raw.len())));
    }
    if Sha256::digest(&raw).as_slice() != checksum.as_slice() {
        return Err(corrupt("checksum mismatch".into()));
    }
    let (point_bytes, rest) = raw.split_at(points * 12);
    let (level_bytes, width_bytes) = rest.split_at(candidates as usize);
    let f = |b: &[u8]| f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
    let points = point_bytes.chunks_exact(12).map(|c| Point3::new(f(&c[0..]), f(&c[4..]), f(&c[8..]))).collect();
    if let Some(bad) = level_bytes.iter().find(|&&l| l as usize > levels) {
        return Err(corrupt(format!("friction level {bad} of {levels}")));
    }
    Ok(ObjectLabels { params, points, levels: level_bytes.to_vec(), widths: width_bytes.to_vec() })
}

/// The labels of object `id` from `dir` when a valid cache file exists, else annotated now
/// and written there. An unreadable cache file is logged and replaced, never trusted.
pub fn load_or_annotate(
    dir: &Path,
    id: &str,
    mesh: &TriMesh,
    params: &LabelParams,
    progress: Option<&ProgressBar>,
) -> Result<(ObjectLabels, LoadedFrom), AnnotateError> {
    let path = cache_path(dir, id, mesh, params);
    if path.exists() {
        match read_labels(&path) {
            Ok(labels) if labels.params == *params => return Ok((labels, LoadedFrom::Cache)),
            Ok(labels) => {
                let reason = format!("{:?} in the file, {:?} asked", labels.params, params);
                tracing::warn!("{}; annotating again", CacheError::Params { path: path.clone(), reason });
            }
            Err(e) => tracing::warn!("{e}; annotating again"),
        }
    }
    let labels = annotate_object(id, mesh, params, progress)?;
    write_labels(&path, &labels)?;
    Ok((labels, LoadedFrom::Computed))
}
