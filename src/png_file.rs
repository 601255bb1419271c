//! Writing an RGB image as a PNG file, complete or not at all (temporary file + rename).

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum PngWriteError {
    #[error("{path}: {error}")]
    Io { path: PathBuf, error: std::io::Error },
    #[error("{path}: {error}")]
    Png { path: PathBuf, error: png::EncodingError },
}

/// Writes `rgb` (row-major, 3 bytes a pixel) as an 8-bit RGB PNG.
pub fn write_rgb_png(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<(), PngWriteError> {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp");
    let temporary = path.with_file_name(name);
    let encode = || -> Result<(), png::EncodingError> {
        let mut encoder = png::Encoder::new(BufWriter::new(File::create(&temporary)?), width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(rgb)?;
        writer.finish()
    };
    if let Err(error) = encode() {
        let _ = std::fs::remove_file(&temporary);
        return Err(PngWriteError::Png { path: path.into(), error });
    }
    std::fs::rename(&temporary, path).map_err(|error| PngWriteError::Io { path: path.into(), error })
}
