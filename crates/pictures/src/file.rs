//! Writing a picture: every image is drawn into a temporary file in the target's folder and
//! then renamed over the target (`lce_output::atomic`), so that an interrupted run never
//! leaves a half-drawn picture behind; the PNG encoder of the pixel-exact pictures, which records
//! the print resolution; the internal drawing failure and its mapping to [`RenderError`].

use std::fs;
use std::io;
use std::path::Path;

use lce_output::atomic::write_atomic_with;

use plotters::drawing::DrawingAreaErrorKind;

use crate::RenderError;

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
    write_atomic_with(path, draw).map_err(|Fail(msg)| RenderError::Draw {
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
