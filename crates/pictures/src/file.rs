//! Writing a picture: every image is drawn into a temporary file in the target's folder and
//! then renamed over the target, so that an interrupted run never leaves a half-drawn
//! picture behind (a rename within one folder is atomic on POSIX file systems and replaces
//! the target on Windows too); the PNG encoder of the pixel-exact pictures, which records
//! the print resolution; the internal drawing failure and its mapping to [`RenderError`].

use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use plotters::drawing::DrawingAreaErrorKind;

use crate::RenderError;

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// The temporary sibling of `path`: `.NAME.PID-N.tmp.EXT` in the same folder, keeping the
/// extension (plotters picks the image format from it). Hidden (leading dot), and unique per
/// process and call, so that concurrent writers of the same target do not clash.
fn temp_path_for(path: &Path) -> PathBuf {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".to_string());
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let pid = std::process::id();
    let name = match path.extension() {
        Some(ext) => format!(".{stem}.{pid}-{n}.tmp.{}", ext.to_string_lossy()),
        None => format!(".{stem}.{pid}-{n}.tmp"),
    };
    dir.join(name)
}

/// Internal failure while drawing into the temporary file.
pub(crate) struct Fail(pub(crate) String);

impl From<io::Error> for Fail {
    fn from(e: io::Error) -> Self {
        Fail(e.to_string())
    }
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for Fail {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        Fail(e.to_string())
    }
}

impl From<png::EncodingError> for Fail {
    fn from(e: png::EncodingError) -> Self {
        Fail(e.to_string())
    }
}

/// The error of data that cannot be drawn into `path`.
pub(crate) fn input_err(path: &Path, msg: impl Into<String>) -> RenderError {
    RenderError::Input {
        path: path.display().to_string(),
        msg: msg.into(),
    }
}

/// The error of points of which a coordinate is not finite, if any is.
pub(crate) fn check_finite<'a, const N: usize>(
    path: &Path,
    points: impl IntoIterator<Item = &'a [f64; N]>,
) -> Result<(), RenderError> {
    if points.into_iter().flatten().any(|v| !v.is_finite()) {
        return Err(input_err(path, "a point coordinate is not finite"));
    }
    Ok(())
}

/// Runs `draw` on a temporary image file next to `path` (same extension, so PNG or GIF as
/// `path` says); when it succeeds and the file exists, renames it to `path`. When `draw` or
/// the rename fails, the temporary file is removed and `path` is left untouched.
pub(crate) fn write_image(
    path: &Path,
    draw: impl FnOnce(&Path) -> Result<(), Fail>,
) -> Result<(), RenderError> {
    let tmp = temp_path_for(path);
    let written = draw(&tmp).and_then(|()| {
        if !tmp.exists() {
            return Err(Fail(format!(
                "the writer for {} produced no file",
                path.display()
            )));
        }
        fs::rename(&tmp, path).map_err(|e| {
            Fail(format!(
                "cannot move {} to {}: {e}",
                tmp.display(),
                path.display()
            ))
        })
    });
    if written.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    written.map_err(|Fail(msg)| RenderError::Draw {
        path: path.display().to_string(),
        msg,
    })
}

/// Writes 8-bit pixels as a PNG; with `dpi`, a pHYs chunk of that resolution (pixels per
/// metre, the unit PNG knows).
pub(crate) fn encode_png(
    tmp: &Path,
    (w, h): (u32, u32),
    colour: png::ColorType,
    data: &[u8],
    dpi: Option<f64>,
) -> Result<(), Fail> {
    let file = fs::File::create(tmp)?;
    let mut out = io::BufWriter::new(file);
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(colour);
        enc.set_depth(png::BitDepth::Eight);
        if let Some(d) = dpi {
            let ppm = pixels_per_metre(d);
            enc.set_pixel_dims(Some(png::PixelDimensions {
                xppu: ppm,
                yppu: ppm,
                unit: png::Unit::Meter,
            }));
        }
        let mut writer = enc.write_header()?;
        writer.write_image_data(data)?;
        writer.finish()?;
    }
    let file = out.into_inner().map_err(|e| Fail(e.to_string()))?;
    file.sync_all()?;
    Ok(())
}

/// A resolution in dots per inch as PNG's pixels per metre (254 dpi = 10 000 /m).
pub fn pixels_per_metre(dpi: f64) -> u32 {
    (dpi / 0.0254).round().clamp(1.0, u32::MAX as f64) as u32
}
