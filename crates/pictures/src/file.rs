//! Writing a picture: every image is drawn into a temporary file in the target's folder and
//! then renamed over the target, so that an interrupted run never leaves a half-drawn
//! picture behind (a rename within one folder is atomic on POSIX file systems and replaces
//! the target on Windows too).

use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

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

/// Calls `f` with a temporary path next to `path` (same extension); when it succeeds and the
/// file exists, renames it to `path`. When `f` or the rename fails, the temporary file is
/// removed and the error returned; `path` is left untouched.
pub(crate) fn write_atomic_with<T, E, F>(path: &Path, f: F) -> Result<T, E>
where
    F: FnOnce(&Path) -> Result<T, E>,
    E: From<io::Error>,
{
    let tmp = temp_path_for(path);
    match f(&tmp) {
        Ok(value) => {
            if !tmp.exists() {
                return Err(E::from(io::Error::new(
                    io::ErrorKind::NotFound,
                    format!("the writer for {} produced no file", path.display()),
                )));
            }
            if let Err(e) = fs::rename(&tmp, path) {
                let _ = fs::remove_file(&tmp);
                return Err(E::from(io::Error::new(
                    e.kind(),
                    format!("cannot move {} to {}: {e}", tmp.display(), path.display()),
                )));
            }
            Ok(value)
        }
        Err(e) => {
            let _ = fs::remove_file(&tmp);
            Err(e)
        }
    }
}
