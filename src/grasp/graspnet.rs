//! The `Grasp` type in GraspNet-1Billion's convention, its 4x4 pose, its TCP pose for the
//! planner, and files a Python user reads without binpick: JSON and `.npy` of graspnetAPI's
//! 17-float rows.
//!
//! # Convention
//! The grasp frame's x is the approach direction, y the closing direction between the
//! fingers, z = x cross y. The translation is the grasp point; the fingertips reach `depth`
//! beyond it along x. Widths, heights and depths in metres.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Matrix4, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Floats per grasp in graspnetAPI's arrays: score, width, height, depth, rotation (9, row
/// major), translation (3), object id.
pub const GRASPNET_FLOATS: usize = 17;

/// Why a grasp file could not be read or written, or a pose is not a grasp frame.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GraspError {
    /// The file could not be read or written.
    #[error("{path}: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        error: std::io::Error,
    },
    /// The file is not a grasp array binpick reads.
    #[error("{path}: {message}")]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        message: String,
    },
    /// Grasps could not be serialised as JSON.
    #[error("{path}: {error}")]
    Json {
        /// The file that was to be written.
        path: PathBuf,
        /// The serialiser's error.
        error: serde_json::Error,
    },
    /// A 4x4 pose is not rigid (not orthonormal, a bad last row, or not finite); the matrix is given.
    #[error("grasp pose is not a rigid transform: {0}")]
    NotRigid(String),
}

/// A 6-DoF parallel-jaw grasp in GraspNet-1Billion's convention (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Grasp {
    /// Grasp frame in the cloud's frame (x approach, y closing).
    pub pose: Isometry3<f64>,
    /// Opening between the fingers.
    pub width: f64,
    /// Finger height (along z).
    pub height: f64,
    /// How far the fingertips reach beyond the grasp point along the approach.
    pub depth: f64,
    /// Confidence, higher is better; comparable within one prediction.
    pub score: f64,
    /// Object the grasp belongs to (scene label), `None` when unknown.
    pub object: Option<u32>,
}

impl Grasp {
    /// The approach direction (the grasp frame's x) in the cloud's frame.
    pub fn approach(&self) -> Vector3<f64> {
        self.pose.rotation * Vector3::x()
    }

    /// The closing direction between the fingers (the grasp frame's y) in the cloud's frame.
    pub fn closing(&self) -> Vector3<f64> {
        self.pose.rotation * Vector3::y()
    }

    /// The homogeneous 4x4 matrix of the grasp frame.
    pub fn matrix(&self) -> Matrix4<f64> {
        self.pose.to_homogeneous()
    }

    /// The grasp frame from a 4x4 matrix, which must be a rigid transform (orthonormal,
    /// right-handed rotation to 1e-6, last row 0 0 0 1).
    pub fn pose_from_matrix(m: &Matrix4<f64>) -> Result<Isometry3<f64>, GraspError> {
        let r: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into();
        let orthonormal =
            (r.transpose() * r - Matrix3::identity()).abs().max() < 1e-6 && (r.determinant() - 1.0).abs() < 1e-6;
        let last_row = (m.fixed_view::<1, 4>(3, 0) - nalgebra::RowVector4::new(0.0, 0.0, 0.0, 1.0)).abs().max() < 1e-9;
        if !(orthonormal && last_row && m.iter().all(|v| v.is_finite())) {
            return Err(GraspError::NotRigid(format!("{m}")));
        }
        let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
        Ok(Isometry3::from_parts(Translation3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]), rotation))
    }

    /// The planner's TCP pose for this grasp: TCP z along the approach, y along the closing
    /// direction, at the pads' centre, `fingertip_past_tcp` short of the fingertips.
    pub fn tcp_pose(&self, fingertip_past_tcp: f64) -> Isometry3<f64> {
        let (x, y) = (self.approach(), self.closing());
        let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[-x.cross(&y), y, x]));
        let centre = self.pose.translation.vector + x * (self.depth - fingertip_past_tcp);
        Isometry3::from_parts(Translation3::from(centre), UnitQuaternion::from_rotation_matrix(&rotation))
    }

    /// graspnetAPI's row: score, width, height, depth, rotation (row major), translation, object id
    /// (-1 when unknown).
    pub fn to_graspnet(&self) -> [f64; GRASPNET_FLOATS] {
        let r = self.pose.rotation.to_rotation_matrix();
        let t = self.pose.translation.vector;
        let mut row = [0.0; GRASPNET_FLOATS];
        row[..4].copy_from_slice(&[self.score, self.width, self.height, self.depth]);
        for i in 0..3 {
            for j in 0..3 {
                row[4 + 3 * i + j] = r[(i, j)];
            }
        }
        row[13..16].copy_from_slice(&[t.x, t.y, t.z]);
        row[16] = self.object.map_or(-1.0, f64::from);
        row
    }

    /// A grasp from one graspnetAPI row (object id -1 for none).
    pub fn from_graspnet(row: &[f64; GRASPNET_FLOATS]) -> Result<Self, GraspError> {
        let mut m = Matrix4::identity();
        for i in 0..3 {
            for j in 0..3 {
                m[(i, j)] = row[4 + 3 * i + j];
            }
            m[(i, 3)] = row[13 + i];
        }
        let object = (row[16] >= 0.0).then_some(row[16] as u32);
        Ok(Self {
            pose: Self::pose_from_matrix(&m)?,
            width: row[1],
            height: row[2],
            depth: row[3],
            score: row[0],
            object,
        })
    }
}

/// Grasps as a JSON array (what `serde_json` makes of [`Grasp`]).
pub fn write_json(path: &Path, grasps: &[Grasp]) -> Result<(), GraspError> {
    let text = serde_json::to_string_pretty(grasps).map_err(|error| GraspError::Json { path: path.into(), error })?;
    crate::atomic_file::write_bytes(path, text.as_bytes()).map_err(|e| GraspError::Io { path: e.path, error: e.error })
}

/// Reads a JSON array of grasps: each either a [`Grasp`] as [`write_json`] writes it, or a
/// graspnetAPI row of 17 numbers.
pub fn read_json(path: &Path) -> Result<Vec<Grasp>, GraspError> {
    let text = std::fs::read_to_string(path).map_err(|error| GraspError::Io { path: path.into(), error })?;
    parse_json(&text, path)
}

/// [`read_json`] of text already in memory; `origin` names it in errors.
pub fn parse_json(text: &str, origin: &Path) -> Result<Vec<Grasp>, GraspError> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Entry {
        Row([f64; GRASPNET_FLOATS]),
        Grasp(Grasp),
    }
    let bad = |message: String| GraspError::Format { path: origin.into(), message };
    let entries: Vec<Entry> = serde_json::from_str(text).map_err(|e| {
        bad(format!("expected a JSON array of grasps or of {GRASPNET_FLOATS}-number graspnetAPI rows: {e}"))
    })?;
    entries
        .into_iter()
        .enumerate()
        .map(|(i, entry)| match entry {
            Entry::Row(row) => Grasp::from_graspnet(&row).map_err(|e| bad(format!("grasp {i}: {e}"))),
            Entry::Grasp(g) => Ok(g),
        })
        .collect()
}

/// Grasps as an `(N, 17)` little-endian float64 `.npy` (format 1.0), the array
/// `graspnetAPI.GraspGroup` holds: `np.load(path)` reads it.
pub fn write_npy(path: &Path, grasps: &[Grasp]) -> Result<(), GraspError> {
    let mut header =
        format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({}, {GRASPNET_FLOATS}), }}", grasps.len());
    // Magic (6) + version (2) + length (2) + header + '\n' must fill whole 64-byte blocks.
    let padding = 64 - (10 + header.len() + 1) % 64;
    header.push_str(&" ".repeat(padding % 64));
    header.push('\n');
    let mut bytes = Vec::with_capacity(10 + header.len() + grasps.len() * GRASPNET_FLOATS * 8);
    bytes.extend_from_slice(b"\x93NUMPY\x01\x00");
    bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    for g in grasps {
        for v in g.to_graspnet() {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
    }
    crate::atomic_file::write_bytes(path, &bytes).map_err(|e| GraspError::Io { path: e.path, error: e.error })
}

/// Reads an `(N, 17)` float64 or float32 little-endian `.npy` of graspnetAPI rows.
pub fn read_npy(path: &Path) -> Result<Vec<Grasp>, GraspError> {
    let bytes = std::fs::read(path).map_err(|error| GraspError::Io { path: path.into(), error })?;
    parse_npy(&bytes, path)
}

/// [`read_npy`] of bytes already in memory; `origin` names them in errors.
pub fn parse_npy(bytes: &[u8], origin: &Path) -> Result<Vec<Grasp>, GraspError> {
    let bad = |message: String| GraspError::Format { path: origin.into(), message };
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        return Err(bad("not a .npy file".into()));
    }
    let (header_len, start) = match bytes[6] {
        1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10),
        2 | 3 if bytes.len() >= 12 => (u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize, 12),
        v => return Err(bad(format!(".npy format version {v} is not supported"))),
    };
    let header = bytes
        .get(start..start + header_len)
        .and_then(|h| std::str::from_utf8(h).ok())
        .ok_or_else(|| bad("truncated header".into()))?;
    let size = if header.contains("'<f8'") {
        8
    } else if header.contains("'<f4'") {
        4
    } else {
        return Err(bad(format!("dtype must be little-endian float64 or float32: {header}")));
    };
    if header.contains("'fortran_order': True") {
        return Err(bad("Fortran-ordered arrays are not supported".into()));
    }
    let data = &bytes[start + header_len..];
    let row_bytes = size * GRASPNET_FLOATS;
    if data.len() % row_bytes != 0 {
        return Err(bad(format!("{} data bytes are not whole rows of {GRASPNET_FLOATS} floats", data.len())));
    }
    data.chunks(row_bytes)
        .enumerate()
        .map(|(i, chunk)| {
            let row: [f64; GRASPNET_FLOATS] = std::array::from_fn(|k| {
                let b = &chunk[k * size..(k + 1) * size];
                if size == 8 {
                    f64::from_le_bytes(b.try_into().expect("8 bytes"))
                } else {
                    f32::from_le_bytes(b.try_into().expect("4 bytes")) as f64
                }
            });
            Grasp::from_graspnet(&row).map_err(|e| bad(format!("grasp {i}: {e}")))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Grasp {
        Grasp {
            pose: Isometry3::new(Vector3::new(0.5, -0.1, 0.05), Vector3::new(0.3, 1.9, -0.7)),
            width: 0.042,
            height: 0.02,
            depth: 0.03,
            score: 0.8,
            object: Some(3),
        }
    }

    #[test]
    fn matrix_and_graspnet_rows_round_trip() {
        let g = sample();
        let back = Grasp::pose_from_matrix(&g.matrix()).unwrap();
        assert!((back.to_homogeneous() - g.matrix()).abs().max() < 1e-12);
        let again = Grasp::from_graspnet(&g.to_graspnet()).unwrap();
        assert!((again.matrix() - g.matrix()).abs().max() < 1e-12);
        assert_eq!((again.width, again.depth, again.score, again.object), (g.width, g.depth, g.score, g.object));
        let mut row = g.to_graspnet();
        row[4] = 2.0; // a stretched rotation
        assert!(matches!(Grasp::from_graspnet(&row), Err(GraspError::NotRigid(_))));
    }

    #[test]
    fn tcp_pose_points_along_the_approach_and_sits_between_the_pads() {
        let g = sample();
        let tcp = g.tcp_pose(0.01);
        assert!((tcp.rotation * Vector3::z() - g.approach()).norm() < 1e-12);
        assert!((tcp.rotation * Vector3::y() - g.closing()).norm() < 1e-12);
        let expected = g.pose.translation.vector + g.approach() * 0.02;
        assert!((tcp.translation.vector - expected).norm() < 1e-12);
    }

    #[test]
    fn npy_and_json_files_round_trip_and_bad_files_are_errors() {
        let dir = tempfile::tempdir().unwrap();
        let grasps = vec![sample(), Grasp { object: None, ..sample() }];
        let npy = dir.path().join("g.npy");
        write_npy(&npy, &grasps).unwrap();
        let bytes = std::fs::read(&npy).unwrap();
        let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!((10 + header_len) % 64, 0, "numpy aligns the data to 64 bytes");
        assert!(std::str::from_utf8(&bytes[10..10 + header_len]).unwrap().contains("'shape': (2, 17)"));
        let back = read_npy(&npy).unwrap();
        assert_eq!(back.len(), 2);
        assert_eq!(back[1].object, None);
        assert!((back[0].matrix() - grasps[0].matrix()).abs().max() < 1e-12);
        let json = dir.path().join("g.json");
        write_json(&json, &grasps).unwrap();
        assert_eq!(read_json(&json).unwrap(), grasps);
        let rows: Vec<Vec<f64>> = grasps.iter().map(|g| g.to_graspnet().to_vec()).collect();
        std::fs::write(&json, serde_json::to_string(&rows).unwrap()).unwrap();
        let from_rows = read_json(&json).unwrap();
        assert!(
            (from_rows[0].matrix() - grasps[0].matrix()).abs().max() < 1e-12 && from_rows[0].score == grasps[0].score
        );
        std::fs::write(&json, "[[1, 2, 3]]").unwrap();
        assert!(read_json(&json).unwrap_err().to_string().contains("17-number"));
        std::fs::write(&npy, &bytes[..bytes.len() - 3]).unwrap();
        assert!(read_npy(&npy).unwrap_err().to_string().contains("whole rows"));
        std::fs::write(&npy, b"not numpy").unwrap();
        assert!(read_npy(&npy).unwrap_err().to_string().contains("g.npy"));
    }
}
