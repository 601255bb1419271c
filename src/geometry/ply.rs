//! PLY files: a reader for any ASCII or binary PLY (scanner clouds, meshes) and binary
//! little-endian writers for clouds and meshes that MeshLab and Open3D open.

use std::collections::HashMap;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use nalgebra::{Point3, Vector3};

use super::{PointCloud, TriMesh};

/// Why a PLY file could not be read or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlyError {
    /// The file could not be opened, read or written.
    #[error("{path}: {error}")]
    Io {
        /// The PLY file.
        path: PathBuf,
        /// The operating system's error.
        error: std::io::Error,
    },
    /// The file is not valid PLY, or lacks the elements and properties asked for.
    #[error("{path}: {message}")]
    Format {
        /// The PLY file.
        path: PathBuf,
        /// What is wrong with its contents.
        message: String,
    },
}

/// Length unit of the coordinates in a PLY file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Unit {
    /// Coordinates are in metres.
    #[default]
    #[serde(alias = "m")]
    Metres,
    /// Coordinates are in millimetres.
    #[serde(alias = "mm")]
    Millimetres,
}

impl Unit {
    /// The factor that turns a coordinate in this unit into metres.
    pub fn to_metres(self) -> f32 {
        match self {
            Unit::Metres => 1.0,
            Unit::Millimetres => 1e-3,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Encoding {
    Ascii,
    Binary { little_endian: bool },
}

#[derive(Debug, Clone, Copy)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    fn decode(self, b: &[u8], little: bool) -> f64 {
        macro_rules! num {
            ($t:ty, $n:expr) => {{
                let arr: [u8; $n] = b[..$n].try_into().expect("slice length checked by caller");
                (if little { <$t>::from_le_bytes(arr) } else { <$t>::from_be_bytes(arr) }) as f64
            }};
        }
        match self {
            Scalar::I8 => b[0] as i8 as f64,
            Scalar::U8 => b[0] as f64,
            Scalar::I16 => num!(i16, 2),
            Scalar::U16 => num!(u16, 2),
            Scalar::I32 => num!(i32, 4),
            Scalar::U32 => num!(u32, 4),
            Scalar::F32 => num!(f32, 4),
            Scalar::F64 => num!(f64, 8),
        }
    }
}

#[derive(Debug, Clone)]
enum PropertyKind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Debug, Clone)]
struct ElementHeader {
    name: String,
    count: usize,
    properties: Vec<(String, PropertyKind)>,
}

/// One element's data: scalar properties by name, list properties by name.
#[derive(Debug, Default)]
struct ElementData {
    scalars: HashMap<String, Vec<f64>>,
    lists: HashMap<String, Vec<Vec<u32>>>,
}

/// The contents of a PLY file, element by element.
#[derive(Debug)]
struct PlyData {
    path: PathBuf,
    elements: HashMap<String, (usize, ElementData)>,
}

impl PlyData {
    fn err(&self, message: impl Into<String>) -> PlyError {
        malformed(&self.path, message)
    }

    fn vertex_column(&self, name: &str) -> Option<&[f64]> {
        self.elements.get("vertex")?.1.scalars.get(name).map(Vec::as_slice)
    }

    fn vertex_count(&self) -> usize {
        self.elements.get("vertex").map_or(0, |e| e.0)
    }

    fn xyz(&self, scale: f32) -> Result<Vec<Point3<f32>>, PlyError> {
        let cols = ["x", "y", "z"].map(|c| self.vertex_column(c));
        let [Some(x), Some(y), Some(z)] = cols else {
            return Err(self.err("the vertex element lacks an x, y or z property"));
        };
        Ok((0..self.vertex_count())
            .map(|i| Point3::new(x[i] as f32 * scale, y[i] as f32 * scale, z[i] as f32 * scale))
            .collect())
    }
}

fn read_ply(path: &Path) -> Result<PlyData, PlyError> {
    let bytes = std::fs::read(path).map_err(|error| PlyError::Io { path: path.into(), error })?;
    parse_ply(&bytes, path)
}

fn parse_ply(bytes: &[u8], path: &Path) -> Result<PlyData, PlyError> {
    let header_end = find_header_end(bytes).ok_or_else(|| malformed(path, "no `end_header` line: not a PLY file"))?;
    let header = std::str::from_utf8(&bytes[..header_end]).map_err(|_| malformed(path, "header is not ASCII text"))?;
    let (encoding, headers) = parse_header(header, path)?;
    let body = &bytes[header_end..];
    let elements = match encoding {
        Encoding::Ascii => read_ascii(body, &headers, path)?,
        Encoding::Binary { little_endian } => read_binary(body, &headers, little_endian, path)?,
    };
    Ok(PlyData { path: path.into(), elements })
}

fn malformed(path: &Path, message: impl Into<String>) -> PlyError {
    PlyError::Format { path: path.into(), message: message.into() }
}

/// Byte offset just past the `end_header` line.
fn find_header_end(bytes: &[u8]) -> Option<usize> {
    const MARK: &[u8] = b"end_header";
    let pos = bytes.windows(MARK.len()).take(1 << 16).position(|w| w == MARK)?;
    let mut end = pos + MARK.len();
    if bytes.get(end) == Some(&b'\r') {
        end += 1;
    }
    if bytes.get(end) == Some(&b'\n') {
        end += 1;
    }
    Some(end)
}

fn parse_header(text: &str, path: &Path) -> Result<(Encoding, Vec<ElementHeader>), PlyError> {
    let mut lines = text.lines().map(str::trim);
    if lines.next() != Some("ply") {
        return Err(malformed(path, "first line is not `ply`"));
    }
    let mut encoding = None;
    let mut elements: Vec<ElementHeader> = Vec::new();
    for (n, line) in lines.enumerate() {
        let words: Vec<&str> = line.split_whitespace().collect();
        let bad = || malformed(path, format!("header line {}: cannot read `{line}`", n + 2));
        match words.as_slice() {
            ["format", "ascii", _] => encoding = Some(Encoding::Ascii),
            ["format", "binary_little_endian", _] => encoding = Some(Encoding::Binary { little_endian: true }),
            ["format", "binary_big_endian", _] => encoding = Some(Encoding::Binary { little_endian: false }),
            ["element", name, count] => elements.push(ElementHeader {
                name: name.to_string(),
                count: count.parse().map_err(|_| bad())?,
                properties: Vec::new(),
            }),
            ["property", "list", count, item, name] => {
                let kind = PropertyKind::List {
                    count: Scalar::parse(count).ok_or_else(bad)?,
                    item: Scalar::parse(item).ok_or_else(bad)?,
                };
                elements.last_mut().ok_or_else(bad)?.properties.push((name.to_string(), kind));
            }
            ["property", ty, name] => {
                let kind = PropertyKind::Scalar(Scalar::parse(ty).ok_or_else(bad)?);
                elements.last_mut().ok_or_else(bad)?.properties.push((name.to_string(), kind));
            }
            ["comment", ..] | ["obj_info", ..] | ["end_header"] | [] => {}
            _ => return Err(bad()),
        }
    }
    Ok((encoding.ok_or_else(|| malformed(path, "header has no `format` line"))?, elements))
}

/// Empty columns for an element, reserving room for at most `capacity` rows (a bad count must not reserve more
/// than the file can hold).
fn new_element_data(header: &ElementHeader, capacity: usize) -> ElementData {
    let capacity = header.count.min(capacity);
    let mut data = ElementData::default();
    for (name, kind) in &header.properties {
        match kind {
            PropertyKind::Scalar(_) => {
                data.scalars.insert(name.clone(), Vec::with_capacity(capacity));
            }
            PropertyKind::List { .. } => {
                data.lists.insert(name.clone(), Vec::with_capacity(capacity));
            }
        }
    }
    data
}

/// One property's values while a binary element is read, kept in property order so that no value needs a name
/// lookup (a 2064 x 1544 PhoXi frame has 3.2 M rows of ten or more properties).
enum Column {
    Scalars(Scalar, Vec<f64>),
    Lists { count: Scalar, item: Scalar, values: Vec<Vec<u32>> },
}

fn read_binary(
    body: &[u8],
    headers: &[ElementHeader],
    little: bool,
    path: &Path,
) -> Result<HashMap<String, (usize, ElementData)>, PlyError> {
    let mut at = 0usize;
    let mut out = HashMap::new();
    for header in headers {
        // Every row takes a byte at least, so a bad count cannot reserve more than the file holds.
        let capacity = header.count.min(body.len());
        let mut columns: Vec<Column> = header
            .properties
            .iter()
            .map(|(_, kind)| match *kind {
                PropertyKind::Scalar(s) => Column::Scalars(s, Vec::with_capacity(capacity)),
                PropertyKind::List { count, item } => {
                    Column::Lists { count, item, values: Vec::with_capacity(capacity) }
                }
            })
            .collect();
        // Rows without properties hold no bytes: a huge count of them would spin for nothing.
        let rows = if header.properties.is_empty() { 0 } else { header.count };
        for row in 0..rows {
            for ((name, _), column) in header.properties.iter().zip(&mut columns) {
                let what = || format!("{} {row} property {name}", header.name);
                let mut take = |size: usize| -> Result<&[u8], PlyError> {
                    let slice = body.get(at..at + size).ok_or_else(|| {
                        malformed(path, format!("file ends inside {} (byte {at} of the body)", what()))
                    })?;
                    at += size;
                    Ok(slice)
                };
                match column {
                    Column::Scalars(s, values) => values.push(s.decode(take(s.size())?, little)),
                    Column::Lists { count, item, values } => {
                        let n = count.decode(take(count.size())?, little);
                        let n = list_len(n).ok_or_else(|| malformed(path, format!("{}: {}", what(), bad_list(n))))?;
                        let raw = take(n * item.size())?;
                        values.push(raw.chunks(item.size()).map(|b| item.decode(b, little) as u32).collect());
                    }
                }
            }
        }
        let mut data = ElementData::default();
        for ((name, _), column) in header.properties.iter().zip(columns) {
            match column {
                Column::Scalars(_, values) => {
                    data.scalars.insert(name.clone(), values);
                }
                Column::Lists { values, .. } => {
                    data.lists.insert(name.clone(), values);
                }
            }
        }
        out.insert(header.name.clone(), (header.count, data));
    }
    Ok(out)
}

/// A list's length read from the file, `None` outside 0..=1024.
fn list_len(n: f64) -> Option<usize> {
    (0.0..=1024.0).contains(&n).then_some(n as usize)
}

fn bad_list(n: f64) -> String {
    format!("list length {n} is not in 0..=1024")
}

fn read_ascii(
    body: &[u8],
    headers: &[ElementHeader],
    path: &Path,
) -> Result<HashMap<String, (usize, ElementData)>, PlyError> {
    let text = std::str::from_utf8(body).map_err(|_| malformed(path, "ASCII body is not text"))?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let mut out = HashMap::new();
    for header in headers {
        // Every row is a line of two bytes at least.
        let mut data = new_element_data(header, body.len() / 2);
        for row in 0..header.count {
            let line =
                lines.next().ok_or_else(|| malformed(path, format!("file ends before {} {row}", header.name)))?;
            let mut words = line.split_whitespace();
            let mut next = |name: &str| -> Result<f64, PlyError> {
                let w = words
                    .next()
                    .ok_or_else(|| malformed(path, format!("{} {row}: missing property {name}", header.name)))?;
                w.parse::<f64>().map_err(|_| {
                    malformed(path, format!("{} {row}: property {name} is `{w}`, not a number", header.name))
                })
            };
            for (name, kind) in &header.properties {
                match kind {
                    PropertyKind::Scalar(_) => {
                        let v = next(name)?;
                        data.scalars.get_mut(name).expect("column created").push(v);
                    }
                    PropertyKind::List { .. } => {
                        let n = next(name)?;
                        let n = list_len(n)
                            .ok_or_else(|| malformed(path, format!("{} {row}: {}", header.name, bad_list(n))))?;
                        let values = (0..n).map(|_| next(name).map(|v| v as u32)).collect::<Result<_, _>>()?;
                        data.lists.get_mut(name).expect("column created").push(values);
                    }
                }
            }
        }
        out.insert(header.name.clone(), (header.count, data));
    }
    Ok(out)
}

/// Reads a point cloud. Points that are (0, 0, 0) (a scanner's invalid pixels in an
/// organised cloud) or not finite are dropped; coordinates are scaled from `unit` to metres.
/// Normals (`nx ny nz`) and labels (`label`) are kept where present.
pub fn read_cloud(path: &Path, unit: Unit) -> Result<PointCloud, PlyError> {
    cloud_of(read_ply(path)?, unit)
}

/// [`read_cloud`] of a file's bytes already in memory; `origin` names them in errors.
pub fn parse_cloud(bytes: &[u8], unit: Unit, origin: &Path) -> Result<PointCloud, PlyError> {
    cloud_of(parse_ply(bytes, origin)?, unit)
}

fn cloud_of(ply: PlyData, unit: Unit) -> Result<PointCloud, PlyError> {
    let points = ply.xyz(unit.to_metres())?;
    let normals = match ["nx", "ny", "nz"].map(|c| ply.vertex_column(c)) {
        [Some(x), Some(y), Some(z)] => {
            Some((0..points.len()).map(|i| Vector3::new(x[i] as f32, y[i] as f32, z[i] as f32)).collect())
        }
        _ => None,
    };
    let labels = ply.vertex_column("label").map(|l| l.iter().map(|&v| v as u32).collect());
    let mut cloud = PointCloud { points, normals, labels };
    let valid: Vec<bool> =
        cloud.points.iter().map(|p| p.coords.iter().all(|c| c.is_finite()) && p.coords != Vector3::zeros()).collect();
    cloud.retain_indices(|i| valid[i]);
    Ok(cloud)
}

/// Reads a triangle mesh (polygons are fanned into triangles) and the optional per-vertex
/// `piece` property that marks which convex piece a vertex belongs to.
pub fn read_mesh(path: &Path) -> Result<(TriMesh, Option<Vec<u16>>), PlyError> {
    mesh_of(read_ply(path)?)
}

/// [`read_mesh`] of a file's bytes already in memory; `origin` names them in errors.
pub fn parse_mesh(bytes: &[u8], origin: &Path) -> Result<(TriMesh, Option<Vec<u16>>), PlyError> {
    mesh_of(parse_ply(bytes, origin)?)
}

fn mesh_of(ply: PlyData) -> Result<(TriMesh, Option<Vec<u16>>), PlyError> {
    let vertices = ply.xyz(1.0)?;
    let faces = ply
        .elements
        .get("face")
        .and_then(|(_, d)| d.lists.get("vertex_indices").or_else(|| d.lists.get("vertex_index")));
    let mut triangles = Vec::new();
    for (f, face) in faces.into_iter().flatten().enumerate() {
        if face.len() < 3 {
            return Err(ply.err(format!("face {f} has {} vertices", face.len())));
        }
        for k in 1..face.len() - 1 {
            triangles.push([face[0], face[k], face[k + 1]]);
        }
    }
    let mesh = TriMesh::new(vertices, triangles);
    if let Some(defect) = mesh.defect() {
        return Err(ply.err(defect));
    }
    let pieces = ply.vertex_column("piece").map(|p| p.iter().map(|&v| v as u16).collect());
    Ok((mesh, pieces))
}

/// Writes a cloud as binary PLY: `x y z`, `nx ny nz` and `label` where the cloud has them,
/// and `red green blue` from `colours`, one per point, for viewers (the caller picks them:
/// `render::write_cloud` colours by label, or by height without labels).
pub fn write_cloud(path: &Path, cloud: &PointCloud, colours: &[[u8; 3]]) -> Result<(), PlyError> {
    if colours.len() != cloud.len() {
        return Err(PlyError::Format {
            path: path.into(),
            message: format!("{} colours for {} points", colours.len(), cloud.len()),
        });
    }
    write_vertices(path, cloud, cloud.labels.as_deref(), Some(colours))
}

/// Writes what a scanner gives of a cloud as binary PLY: `x y z`, and `nx ny nz` where the
/// cloud has normals; no labels and no colours (what a predictor outside binpick reads).
pub fn write_scan(path: &Path, cloud: &PointCloud) -> Result<(), PlyError> {
    write_vertices(path, cloud, None, None)
}

fn write_vertices(
    path: &Path,
    cloud: &PointCloud,
    labels: Option<&[u32]>,
    colours: Option<&[[u8; 3]]>,
) -> Result<(), PlyError> {
    let mut header = format!(
        "ply\nformat binary_little_endian 1.0\ncomment binpick point cloud, metres\nelement vertex {}\n\
         property float x\nproperty float y\nproperty float z\n",
        cloud.len()
    );
    if cloud.normals.is_some() {
        header += "property float nx\nproperty float ny\nproperty float nz\n";
    }
    if labels.is_some() {
        header += "property uint label\n";
    }
    if colours.is_some() {
        header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    }
    header += "end_header\n";
    write_with(path, |w| {
        w.write_all(header.as_bytes())?;
        for i in 0..cloud.len() {
            write_f32s(w, cloud.points[i].coords.as_slice())?;
            if let Some(n) = &cloud.normals {
                write_f32s(w, n[i].as_slice())?;
            }
            if let Some(l) = labels {
                w.write_all(&l[i].to_le_bytes())?;
            }
            if let Some(c) = colours {
                w.write_all(&c[i])?;
            }
        }
        Ok(())
    })
}

/// Writes a mesh as binary PLY, with a per-vertex `piece` property when given.
pub fn write_mesh(path: &Path, mesh: &TriMesh, pieces: Option<&[u16]>) -> Result<(), PlyError> {
    let mut header = format!(
        "ply\nformat binary_little_endian 1.0\ncomment binpick mesh, metres\nelement vertex {}\n\
         property float x\nproperty float y\nproperty float z\n",
        mesh.vertices.len()
    );
    if pieces.is_some() {
        header += "property ushort piece\n";
    }
    header += &format!("element face {}\nproperty list uchar uint vertex_indices\nend_header\n", mesh.triangles.len());
    write_with(path, |w| {
        w.write_all(header.as_bytes())?;
        for (i, v) in mesh.vertices.iter().enumerate() {
            write_f32s(w, v.coords.as_slice())?;
            if let Some(p) = pieces {
                w.write_all(&p[i].to_le_bytes())?;
            }
        }
        for t in &mesh.triangles {
            w.write_all(&[3])?;
            for i in t {
                w.write_all(&i.to_le_bytes())?;
            }
        }
        Ok(())
    })
}

fn write_f32s(w: &mut impl Write, values: &[f32]) -> std::io::Result<()> {
    values.iter().try_for_each(|v| w.write_all(&v.to_le_bytes()))
}

fn write_with(path: &Path, body: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>) -> Result<(), PlyError> {
    crate::atomic_file::write_atomically(path, body).map_err(|e| PlyError::Io { path: e.path, error: e.error })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shapes::cuboid;

    fn sample_cloud() -> PointCloud {
        PointCloud {
            points: vec![Point3::new(0.1, -0.2, 0.3), Point3::new(1.5, 2.25, -0.125)],
            normals: Some(vec![Vector3::z(), Vector3::new(0.6, 0.8, 0.0)]),
            labels: Some(vec![0, 7]),
        }
    }

    #[test]
    fn cloud_round_trip_is_exact() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("c.ply");
        write_cloud(&path, &sample_cloud(), &[[1, 2, 3], [4, 5, 6]]).unwrap();
        assert_eq!(read_cloud(&path, Unit::Metres).unwrap(), sample_cloud());
    }

    #[test]
    fn mesh_round_trip_keeps_pieces() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.ply");
        let mesh = cuboid([0.1, 0.2, 0.3], [0.0; 3]);
        let pieces: Vec<u16> = (0..8).map(|i| i % 2).collect();
        write_mesh(&path, &mesh, Some(&pieces)).unwrap();
        let (back, back_pieces) = read_mesh(&path).unwrap();
        assert_eq!(back, mesh);
        assert_eq!(back_pieces, Some(pieces));
    }

    #[test]
    fn organised_ascii_millimetre_cloud_drops_invalid_points() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("scan.ply");
        std::fs::write(
            &path,
            "ply\nformat ascii 1.0\nobj_info width 2 height 2\nelement vertex 4\nproperty float x\n\
             property float y\nproperty float z\nend_header\n0 0 0\n100 200 1000\nnan 1 1\n-50 0 950\n",
        )
        .unwrap();
        let cloud = read_cloud(&path, Unit::Millimetres).unwrap();
        assert_eq!(cloud.len(), 2);
        assert!((cloud.points[0] - Point3::new(0.1, 0.2, 1.0)).norm() < 1e-6);
        assert!((cloud.points[1].x + 0.05).abs() < 1e-6);
    }

    #[test]
    fn big_endian_double_cloud_reads() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("be.ply");
        let mut bytes = b"ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty double x\n\
            property double y\nproperty double z\nend_header\n"
            .to_vec();
        for v in [1.0f64, 2.0, 3.0] {
            bytes.extend_from_slice(&v.to_be_bytes());
        }
        std::fs::write(&path, bytes).unwrap();
        assert_eq!(read_cloud(&path, Unit::Metres).unwrap().points, vec![Point3::new(1.0, 2.0, 3.0)]);
    }

    #[test]
    fn malformed_files_give_errors_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let cases: [(&str, &[u8], &str); 6] = [
            ("notply.ply", b"hello world", "end_header"),
            ("trunc.ply", b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n\0\0\0\0", "file ends"),
            ("noxyz.ply", b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float q\nend_header\n1\n", "x, y or z"),
            ("badnum.ply", b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 two 3\n", "`two`"),
            // A count far beyond the file must fail on the data, not reserve memory for it.
            ("hugecount.ply", b"ply\nformat binary_little_endian 1.0\nelement vertex 99999999999999\nproperty float x\nproperty float y\nproperty float z\nend_header\n\0\0\0\0", "file ends"),
            ("hugeascii.ply", b"ply\nformat ascii 1.0\nelement vertex 99999999999999\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n", "file ends before"),
        ];
        for (name, bytes, expected) in cases {
            let path = dir.path().join(name);
            std::fs::write(&path, bytes).unwrap();
            let message = read_cloud(&path, Unit::Metres).unwrap_err().to_string();
            assert!(message.contains(name) && message.contains(expected), "{name}: {message}");
        }
        let message = read_cloud(&dir.path().join("missing.ply"), Unit::Metres).unwrap_err().to_string();
        assert!(message.contains("missing.ply"), "{message}");
    }
}
