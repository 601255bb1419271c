//! GraNet's training dataset on disk: one file per sample (a workspace-cropped capture, its
//! viewpoint and its [`SceneTargets`]), the folder's `dataset.json`, the scene-wise
//! train/validation split, seeded epoch orders and augmentation. `binpick dataset generate`
//! (`app::dataset`) writes the folders.
//!
//! # Sample file `<scene>-v<view>.bpds` (little endian)
//! `b"BPGRDSMP"`, format version (u32), the payload's raw and compressed lengths (u64 each),
//! the first 16 bytes of its SHA-256, then the payload, lz4 block compressed:
//! - name length (u32) and name (UTF-8); points `n`, rows `r`, views, angles, depths (u32 each);
//! - viewpoint (3 f32); points (`n` x 3 f32);
//! - per point: objectness (u8, 0 or 1), value (f32), DoV (u8), row (u32, `u32::MAX` for none);
//! - view scores (`r` x views), grid scores and grid widths (`r` x depths x angles each), every
//!   table quantised to u16 over its own `[min, max]`, stored as min and max (f32) then the
//!   u16s: `x = min + q (max - min) / 65535`. The error is at most `(max - min) / 131070`
//!   (scores span `ln(1.2 / 0.1) = 2.48` at most: 1.9e-5; widths 0.1 m: 0.8 um), and the
//!   table's minimum (0, an invalid candidate) comes back exactly.
//!
//! Points, viewpoint, objectness, value, DoV and rows are exact. A file that does not parse,
//! fails its checksum, has inconsistent counts or non-finite values is a [`DatasetError`]
//! naming it.

use std::path::{Path, PathBuf};

use nalgebra::{Point3, Rotation3, Vector3};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::GranetError;
use super::targets::SceneTargets;
use crate::grasp::views::view_sources;

/// The first bytes of every sample file.
const MAGIC: &[u8; 8] = b"BPGRDSMP";
/// Version of the sample file and `dataset.json` layout; bumped when it changes.
pub const FORMAT_VERSION: u32 = 1;
/// Extension of sample files.
pub const SAMPLE_EXTENSION: &str = "bpds";
/// The folder's description, written by `binpick dataset generate`.
pub const DATASET_FILE: &str = "dataset.json";
/// Magic, version, two lengths, checksum.
const HEADER_BYTES: usize = 8 + 4 + 8 + 8 + 16;
/// Bounds that keep a corrupt header from asking for absurd allocations.
const MAX_RAW_BYTES: u64 = 1 << 31;
const MAX_NAME_BYTES: usize = 4096;

/// Why a dataset folder or sample file could not be read or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DatasetError {
    /// A file or folder could not be read.
    #[error("{path}: {error}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The operating system's reason.
        error: std::io::Error,
    },
    /// A sample file could not be written.
    #[error(transparent)]
    Write(#[from] crate::atomic_file::WriteError),
    /// The file does not start with the sample magic: not a sample file.
    #[error("{path}: not a binpick dataset sample (bad magic)")]
    Magic {
        /// The file.
        path: PathBuf,
    },
    /// A sample file or `dataset.json` of another format version.
    #[error("{path}: dataset format version {found}, this build reads {FORMAT_VERSION}")]
    Version {
        /// The file.
        path: PathBuf,
        /// The version it says it has.
        found: u32,
    },
    /// The file is cut short, fails its checksum or holds inconsistent or non-finite values.
    #[error("{path}: truncated or corrupt: {reason}")]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// A sample refused before writing: inconsistent tables, non-finite values or counts
    /// beyond u32.
    #[error("{path}: sample not written: {reason}")]
    BadSample {
        /// Where it would have gone.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// The folder cannot be listed, holds no sample, or lacks the sample asked for.
    #[error("{dir}: {reason}")]
    Folder {
        /// The dataset folder.
        dir: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// A folder being resumed was generated with other options.
    #[error("{dir}: holds a different dataset ({what}); resume with the same options or use another --out")]
    Mismatch {
        /// The dataset folder.
        dir: PathBuf,
        /// Which option differs.
        what: String,
    },
    /// A scene view's labels do not make consistent targets.
    #[error("scene `{scene}`, view {view}: {error}")]
    Targets {
        /// The scene's name.
        scene: String,
        /// The view's index in the scene.
        view: usize,
        /// What is inconsistent.
        error: GranetError,
    },
}

/// One training sample: a cropped capture (base frame, metres), where it was seen from, and
/// its targets, indexed like `points`.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// `<scene>-v<view>`, the file's stem.
    pub name: String,
    /// The cropped capture, base frame, metres.
    pub points: Vec<Point3<f32>>,
    /// The scanner's camera centre.
    pub viewpoint: Point3<f32>,
    /// What the loss compares the network's outputs with, per point of `points`.
    pub targets: SceneTargets,
}

impl Sample {
    /// The scene a sample name belongs to: the name without its `-v<view>` suffix.
    pub fn scene_of(name: &str) -> &str {
        match name.rsplit_once("-v") {
            Some((scene, view)) if !view.is_empty() && view.bytes().all(|b| b.is_ascii_digit()) => scene,
            _ => name,
        }
    }

    /// The name of view `view` of `scene`.
    pub fn name_of(scene: &str, view: usize) -> String {
        format!("{scene}-v{view}")
    }

    /// Why the sample cannot be stored or trained on, if it cannot.
    fn problem(&self) -> Option<String> {
        if let Err(e) = self.targets.check(self.points.len()) {
            return Some(e.to_string());
        }
        if let Some(i) = self.points.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
            return Some(format!("point {i} is not finite"));
        }
        if !self.viewpoint.iter().all(|c| c.is_finite()) {
            return Some(format!("viewpoint {} is not finite", self.viewpoint));
        }
        let t = &self.targets;
        let too_big = |v: usize| u32::try_from(v).is_err();
        if [self.points.len(), t.rows(), t.views, t.angles, t.depths].into_iter().any(too_big) {
            return Some("a count exceeds u32".into());
        }
        None
    }
}

/// Writes `sample` to `path`, whole or not at all.
pub fn write_sample(path: &Path, sample: &Sample) -> Result<(), DatasetError> {
    if let Some(reason) = sample.problem() {
        return Err(DatasetError::BadSample { path: path.into(), reason });
    }
    let t = &sample.targets;
    let n = sample.points.len();
    let mut raw = Vec::with_capacity(n * 25 + t.view_scores.len() * 2 + t.scores.len() * 4 + 256);
    put_u32(&mut raw, sample.name.len() as u32);
    raw.extend_from_slice(sample.name.as_bytes());
    for count in [n, t.rows(), t.views, t.angles, t.depths] {
        put_u32(&mut raw, count as u32);
    }
    put_f32s(&mut raw, sample.viewpoint.iter().copied());
    put_f32s(&mut raw, sample.points.iter().flat_map(|p| p.iter().copied()));
    raw.extend(t.objectness.iter().map(|&o| u8::from(o)));
    put_f32s(&mut raw, t.value.iter().copied());
    raw.extend_from_slice(&t.dov);
    for row in &t.row {
        put_u32(&mut raw, row.unwrap_or(u32::MAX));
    }
    for table in [&t.view_scores, &t.scores, &t.widths] {
        put_quantised(&mut raw, table);
    }
    let compressed = lz4_flex::block::compress(&raw);
    let mut bytes = Vec::with_capacity(HEADER_BYTES + compressed.len());
    bytes.extend_from_slice(MAGIC);
    put_u32(&mut bytes, FORMAT_VERSION);
    bytes.extend_from_slice(&(raw.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&(compressed.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&Sha256::digest(&raw)[..16]);
    bytes.extend_from_slice(&compressed);
    crate::atomic_file::write_bytes(path, &bytes)?;
    Ok(())
}

/// Reads a sample [`write_sample`] wrote (see the module doc for what is checked).
pub fn read_sample(path: &Path) -> Result<Sample, DatasetError> {
    let bytes = std::fs::read(path).map_err(|error| DatasetError::Io { path: path.into(), error })?;
    let corrupt = |reason: String| DatasetError::Corrupt { path: path.into(), reason };
    let (raw_len, compressed_len) = parse_header(path, &bytes)?;
    let body = &bytes[HEADER_BYTES..];
    if body.len() as u64 != compressed_len {
        return Err(corrupt(format!("{} compressed bytes, the header says {compressed_len}", body.len())));
    }
    let raw = lz4_flex::block::decompress(body, raw_len as usize).map_err(|e| corrupt(e.to_string()))?;
    if Sha256::digest(&raw)[..16] != bytes[28..HEADER_BYTES] {
        return Err(corrupt("checksum mismatch".into()));
    }
    let sample = parse_payload(&raw, path)?;
    match sample.problem() {
        Some(reason) => Err(corrupt(reason)),
        None => Ok(sample),
    }
}

/// Checks magic and version; returns the raw and compressed payload lengths.
fn parse_header(path: &Path, bytes: &[u8]) -> Result<(u64, u64), DatasetError> {
    if bytes.len() < 8 || &bytes[..8] != MAGIC {
        return Err(DatasetError::Magic { path: path.into() });
    }
    if bytes.len() < HEADER_BYTES {
        return Err(DatasetError::Corrupt {
            path: path.into(),
            reason: format!("{} bytes, no whole header", bytes.len()),
        });
    }
    let found = u32::from_le_bytes(bytes[8..12].try_into().unwrap_or_default());
    if found != FORMAT_VERSION {
        return Err(DatasetError::Version { path: path.into(), found });
    }
    let u64_at = |at: usize| u64::from_le_bytes(bytes[at..at + 8].try_into().unwrap_or_default());
    let raw_len = u64_at(12);
    if raw_len > MAX_RAW_BYTES {
        return Err(DatasetError::Corrupt { path: path.into(), reason: format!("payload of {raw_len} bytes") });
    }
    Ok((raw_len, u64_at(20)))
}

/// A little-endian reader of the payload of `path` that reports running out as
/// [`DatasetError::Corrupt`] instead of panicking.
struct Reader<'a> {
    bytes: &'a [u8],
    path: &'a Path,
}

impl<'a> Reader<'a> {
    fn corrupt(&self, reason: String) -> DatasetError {
        DatasetError::Corrupt { path: self.path.into(), reason }
    }

    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], DatasetError> {
        if self.bytes.len() < n {
            return Err(self.corrupt(format!("payload ends in {what}")));
        }
        let (head, tail) = self.bytes.split_at(n);
        self.bytes = tail;
        Ok(head)
    }

    fn u32(&mut self, what: &str) -> Result<u32, DatasetError> {
        Ok(u32::from_le_bytes(self.take(4, what)?.try_into().unwrap_or_default()))
    }

    fn f32s(&mut self, n: usize, what: &str) -> Result<Vec<f32>, DatasetError> {
        let len = n.checked_mul(4).ok_or_else(|| self.corrupt("overflow".into()))?;
        let bytes = self.take(len, what)?;
        Ok(bytes.chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().unwrap_or_default())).collect())
    }

    fn quantised(&mut self, n: usize, what: &str) -> Result<Vec<f32>, DatasetError> {
        let range = self.f32s(2, what)?;
        let (lo, hi) = (range[0], range[1]);
        if !lo.is_finite() || !hi.is_finite() || hi < lo {
            return Err(self.corrupt(format!("{what}: range {lo}..{hi}")));
        }
        let step = (hi - lo) / f32::from(u16::MAX);
        let len = n.checked_mul(2).ok_or_else(|| self.corrupt("overflow".into()))?;
        let bytes = self.take(len, what)?;
        Ok(bytes.chunks_exact(2).map(|c| lo + f32::from(u16::from_le_bytes([c[0], c[1]])) * step).collect())
    }
}

/// The sample in the decompressed payload `raw` of the file `path`.
fn parse_payload(raw: &[u8], path: &Path) -> Result<Sample, DatasetError> {
    let mut r = Reader { bytes: raw, path };
    let name_len = r.u32("the name length")? as usize;
    if name_len > MAX_NAME_BYTES {
        return Err(r.corrupt(format!("name of {name_len} bytes")));
    }
    let name_bytes = r.take(name_len, "the name")?;
    let name = std::str::from_utf8(name_bytes).map_err(|e| r.corrupt(format!("name: {e}")))?.to_string();
    let mut counts = [0usize; 5];
    for c in &mut counts {
        *c = r.u32("the counts")? as usize;
    }
    let [n, rows, views, angles, depths] = counts;
    // The whole layout's size from the counts, before any allocation they ask for.
    let grid = rows as u128 * depths as u128 * angles as u128;
    let expected = 12 + n as u128 * 22 + (8 + 2 * rows as u128 * views as u128) + 2 * (8 + 2 * grid);
    if expected != r.bytes.len() as u128 {
        return Err(r.corrupt(format!(
            "{n} points, {rows} rows of {views} views and {depths} x {angles} grids need {expected} more bytes, the payload has {}",
            r.bytes.len()
        )));
    }
    let v = r.f32s(3, "the viewpoint")?;
    let viewpoint = Point3::new(v[0], v[1], v[2]);
    let points = r.f32s(3 * n, "the points")?.chunks_exact(3).map(|c| Point3::new(c[0], c[1], c[2])).collect();
    let objectness = r.take(n, "objectness")?;
    if let Some(i) = objectness.iter().position(|&o| o > 1) {
        return Err(r.corrupt(format!("objectness of point {i} is {}", objectness[i])));
    }
    let objectness = objectness.iter().map(|&o| o == 1).collect();
    let value = r.f32s(n, "values")?;
    let dov = r.take(n, "DoV classes")?.to_vec();
    let row = r.take(4 * n, "rows")?;
    let row = row
        .chunks_exact(4)
        .map(|c| Some(u32::from_le_bytes([c[0], c[1], c[2], c[3]])).filter(|&r| r != u32::MAX))
        .collect();
    let grid = grid as usize;
    let view_scores = r.quantised(rows * views, "view scores")?;
    let scores = r.quantised(grid, "grid scores")?;
    let widths = r.quantised(grid, "grid widths")?;
    let targets = SceneTargets { objectness, value, dov, row, views, angles, depths, view_scores, scores, widths };
    Ok(Sample { name, points, viewpoint, targets })
}

fn put_u32(out: &mut Vec<u8>, v: u32) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn put_f32s(out: &mut Vec<u8>, values: impl Iterator<Item = f32>) {
    for v in values {
        out.extend_from_slice(&v.to_le_bytes());
    }
}

/// `table` as its min and max then u16 steps between them (the module doc's layout).
fn put_quantised(out: &mut Vec<u8>, table: &[f32]) {
    let (lo, hi) = table.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (0.0, 0.0) };
    put_f32s(out, [lo, hi].into_iter());
    let span = hi - lo;
    for &v in table {
        let q = if span > 0.0 { ((v - lo) / span * f32::from(u16::MAX)).round() as u16 } else { 0 };
        out.extend_from_slice(&q.to_le_bytes());
    }
}

/// What `dataset.json` says about a generated folder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DatasetInfo {
    /// [`FORMAT_VERSION`] when written.
    pub format_version: u32,
    /// The options the samples follow from (scene set, scenes, views, seed).
    pub options: serde_json::Value,
    /// The cell config the samples were made with.
    pub config: serde_json::Value,
    /// Scenes the options ask for.
    pub scenes: usize,
    /// Views (captures) per scene the options ask for.
    pub views: usize,
    /// Sample files in the folder when written.
    pub samples: usize,
}

/// A folder of samples, sorted by name.
#[derive(Debug, Clone)]
pub struct Dataset {
    dir: PathBuf,
    paths: Vec<PathBuf>,
    names: Vec<String>,
    info: Option<DatasetInfo>,
}

impl Dataset {
    /// The samples of `dir`. Errors when the folder is missing or holds no sample, when its
    /// `dataset.json` (optional: a folder of [`write_sample`] files opens too) or any sample
    /// file is of another format version.
    pub fn open(dir: &Path) -> Result<Dataset, DatasetError> {
        let folder = |reason: String| DatasetError::Folder { dir: dir.into(), reason };
        let entries = std::fs::read_dir(dir).map_err(|e| folder(format!("cannot list the dataset folder: {e}")))?;
        let info = read_info(dir)?;
        if let Some(info) = &info
            && info.format_version != FORMAT_VERSION
        {
            return Err(DatasetError::Version { path: dir.join(DATASET_FILE), found: info.format_version });
        }
        let mut paths = Vec::new();
        for entry in entries {
            let path = entry.map_err(|e| folder(e.to_string()))?.path();
            if path.extension().is_some_and(|e| e == SAMPLE_EXTENSION) && path.is_file() {
                paths.push(path);
            }
        }
        if paths.is_empty() {
            return Err(folder(format!("no .{SAMPLE_EXTENSION} samples (make some with `binpick dataset generate`)")));
        }
        paths.sort();
        for path in &paths {
            check_header(path)?;
        }
        let names = paths.iter().map(|p| p.file_stem().unwrap_or_default().to_string_lossy().into_owned()).collect();
        Ok(Dataset { dir: dir.into(), paths, names, info })
    }

    /// The samples of several folders as one dataset (each opened as [`Dataset::open`] does),
    /// sorted by name; the first folder's `dataset.json` is [`Dataset::info`]. A sample name
    /// in two folders is an error: a scene would be trained on twice, or on both sides of the
    /// validation split.
    pub fn open_all(dirs: &[PathBuf]) -> Result<Dataset, DatasetError> {
        let (first, rest) = dirs
            .split_first()
            .ok_or_else(|| DatasetError::Folder { dir: PathBuf::new(), reason: "no dataset folder given".into() })?;
        let mut dataset = Dataset::open(first)?;
        if rest.is_empty() {
            return Ok(dataset);
        }
        let mut samples: Vec<(String, PathBuf)> = dataset.names.drain(..).zip(dataset.paths.drain(..)).collect();
        for dir in rest {
            let more = Dataset::open(dir)?;
            samples.extend(more.names.into_iter().zip(more.paths));
        }
        samples.sort();
        if let Some(pair) = samples.windows(2).find(|w| w[0].0 == w[1].0) {
            return Err(DatasetError::Folder {
                dir: pair[1].1.parent().unwrap_or(Path::new("")).into(),
                reason: format!("sample {} is also in {}", pair[0].0, pair[0].1.display()),
            });
        }
        (dataset.names, dataset.paths) = samples.into_iter().unzip();
        Ok(dataset)
    }

    /// The dataset folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// `dataset.json`, when the folder has one.
    pub fn info(&self) -> Option<&DatasetInfo> {
        self.info.as_ref()
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.paths.len()
    }

    /// Whether there are no samples (never, for a `Dataset` that `open` returned).
    pub fn is_empty(&self) -> bool {
        self.paths.is_empty()
    }

    /// Sample names (file stems), sorted; index `i` is sample `i`.
    pub fn names(&self) -> Vec<String> {
        self.names.clone()
    }

    /// The file of sample `index`, `None` past the end.
    pub fn path(&self, index: usize) -> Option<&Path> {
        self.paths.get(index).map(PathBuf::as_path)
    }

    /// Reads sample `index`; an error past the end or for a bad file.
    pub fn load(&self, index: usize) -> Result<Sample, DatasetError> {
        let path = self.paths.get(index).ok_or_else(|| DatasetError::Folder {
            dir: self.dir.clone(),
            reason: format!("sample {index} asked of {}", self.paths.len()),
        })?;
        read_sample(path)
    }

    /// (training, validation) sample indices, ascending. Whole scenes go to one side (views
    /// of a scene are near duplicates): scenes ordered by a hash of their name, the first
    /// `round(fraction x scenes)` validate; at least one scene on each side when there are
    /// two or more and `0 < fraction < 1`. Deterministic, and a scene keeps its side mostly
    /// when scenes are added.
    pub fn split(&self, validation_fraction: f64) -> (Vec<usize>, Vec<usize>) {
        let mut scenes: Vec<&str> = self.names.iter().map(|n| Sample::scene_of(n)).collect();
        scenes.sort_unstable();
        scenes.dedup();
        scenes.sort_by_key(|s| (fnv1a(s), *s));
        let count = scenes.len();
        let fraction = if validation_fraction.is_nan() { 0.0 } else { validation_fraction.clamp(0.0, 1.0) };
        let mut k = (fraction * count as f64).round() as usize;
        if count >= 2 && fraction > 0.0 && fraction < 1.0 {
            k = k.clamp(1, count - 1);
        }
        let validation: std::collections::HashSet<&str> = scenes[..k].iter().copied().collect();
        (0..self.names.len()).partition(|&i| !validation.contains(Sample::scene_of(&self.names[i])))
    }

    /// `indices` shuffled, the same for the same `(seed, epoch)`.
    pub fn epoch_order(indices: &[usize], seed: u64, epoch: u64) -> Vec<usize> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(epoch);
        let mut order = indices.to_vec();
        order.shuffle(&mut rng);
        order
    }
}

/// `dir/dataset.json`, `None` when absent.
pub fn read_info(dir: &Path) -> Result<Option<DatasetInfo>, DatasetError> {
    let path = dir.join(DATASET_FILE);
    match std::fs::read_to_string(&path) {
        Ok(text) => {
            serde_json::from_str(&text).map(Some).map_err(|e| DatasetError::Corrupt { path, reason: e.to_string() })
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(error) => Err(DatasetError::Io { path, error }),
    }
}

/// Magic and version of a sample file, reading only its header.
fn check_header(path: &Path) -> Result<(), DatasetError> {
    use std::io::Read;
    let io = |error| DatasetError::Io { path: path.into(), error };
    let mut header = Vec::with_capacity(HEADER_BYTES);
    std::fs::File::open(path).map_err(io)?.take(HEADER_BYTES as u64).read_to_end(&mut header).map_err(io)?;
    parse_header(path, &header).map(|_| ())
}

/// 64-bit FNV-1a: a stable hash (std's is not promised stable across releases).
fn fnv1a(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// How [`augment`] perturbs a sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Augmentation {
    /// A uniform random rotation about the vertical axis through the cloud's centroid.
    pub rotate: bool,
    /// Sigma of the Gaussian jitter of every coordinate, metres (0: none).
    pub jitter: f32,
}

/// `sample` rotated (points and viewpoint) and jittered (points), from `seed`. Per-point
/// targets stay with their points; view scores are re-indexed to the rotated world's views
/// by [`view_sources`], which keeps every row's best score at the view nearest to `R` times
/// its old best view. A row's grid is kept: graspnet's in-plane frame
/// ([`crate::grasp::views::approach_frame`]) turns with rotations about z, so the grid at the
/// old best view is the grid at the rotated one.
pub fn augment(sample: &Sample, augmentation: &Augmentation, seed: u64) -> Sample {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = sample.clone();
    if augmentation.rotate && !sample.points.is_empty() {
        let angle = rng.random_range(0.0..std::f64::consts::TAU);
        let rotation = Rotation3::from_axis_angle(&Vector3::z_axis(), angle);
        let centroid =
            sample.points.iter().fold(Vector3::zeros(), |s, p| s + p.coords.cast::<f64>()) / sample.points.len() as f64;
        let turn = |p: &Point3<f32>| Point3::from(rotation * (p.coords.cast::<f64>() - centroid) + centroid).cast();
        out.points = sample.points.iter().map(turn).collect();
        out.viewpoint = turn(&sample.viewpoint);
        let t = &sample.targets;
        let sources = view_sources(t.views, &rotation);
        for (new, old) in out.targets.view_scores.chunks_exact_mut(t.views).zip(t.view_scores.chunks_exact(t.views)) {
            for (slot, from) in new.iter_mut().zip(&sources) {
                *slot = from.iter().map(|&v| old[v]).fold(f32::NEG_INFINITY, f32::max);
            }
        }
    }
    if augmentation.jitter > 0.0 {
        let sigma = augmentation.jitter;
        for p in &mut out.points {
            for c in p.iter_mut() {
                *c += sigma * rng.sample::<f32, _>(StandardNormal);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scene_names_drop_the_view_suffix_only() {
        assert_eq!(Sample::scene_of("train-pile-003-v1"), "train-pile-003");
        assert_eq!(Sample::scene_of(&Sample::name_of("a-v", 12)), "a-v");
        assert_eq!(Sample::scene_of("train-pile-003"), "train-pile-003");
        assert_eq!(Sample::scene_of("x-vy"), "x-vy");
    }
}
