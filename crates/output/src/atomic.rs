//! Atomic file output: every result file is first written to a temporary file in the same
//! folder and then renamed over the target, so that a crash or an interrupted run never leaves
//! a half-written `result.json`, `pattern.png` or `shape.vtu` behind. (A rename within one
//! folder is atomic on POSIX file systems and replaces the target on Windows too.)

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// The temporary sibling of `path`: `.NAME.PID-N.tmp.EXT` in the same folder, keeping the
/// extension (plotters and other writers pick the format from it). Hidden (leading dot), and
/// unique per process and call, so that concurrent writers of the same target do not clash.
pub fn temp_path_for(path: &Path) -> PathBuf {
    let dir = parent_dir(path);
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

fn parent_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Writes `bytes` to `path` atomically: a temporary file in the same folder is written,
/// flushed to disk and renamed over `path`. On error the temporary file is removed and
/// `path` is left as it was.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_atomic_with(path, |tmp| -> io::Result<()> {
        let mut f = fs::File::create(tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        Ok(())
    })
}

/// Atomic write for writers that need a path of their own (plotters' bitmap backend, for
/// example): `f` is called with a temporary path in the same folder as `path` and with the
/// same extension; when it succeeds (and the file exists) the temporary file is renamed to
/// `path`. When `f` fails, or the rename fails, the temporary file is removed and the error
/// returned; `path` is left untouched.
pub fn write_atomic_with<T, E, F>(path: &Path, f: F) -> Result<T, E>
where
    F: FnOnce(&Path) -> Result<T, E>,
    E: From<io::Error>,
{
    let tmp = temp_path_for(path);
    let result = f(&tmp);
    match result {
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

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn temp_dir(tag: &str) -> PathBuf {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let d = std::env::temp_dir().join(format!("lce-atomic-{tag}-{}-{n}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    fn leftovers(dir: &Path) -> Vec<String> {
        fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains(".tmp"))
            .collect()
    }

    #[test]
    fn writes_and_replaces() {
        let d = temp_dir("basic");
        let p = d.join("result.json");
        write_atomic(&p, b"first").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"first");
        write_atomic(&p, b"second, longer").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"second, longer");
        assert!(leftovers(&d).is_empty());
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn temp_path_keeps_extension_and_folder() {
        let t = temp_path_for(Path::new("out/run/pattern.png"));
        assert_eq!(t.parent().unwrap(), Path::new("out/run"));
        assert_eq!(t.extension().unwrap(), "png");
        assert!(t
            .file_name()
            .unwrap()
            .to_string_lossy()
            .starts_with(".pattern."));
        let t = temp_path_for(Path::new("plain"));
        assert_eq!(t.parent().unwrap(), Path::new("."));
    }

    #[test]
    fn failure_leaves_target_untouched() {
        let d = temp_dir("fail");
        let p = d.join("shape.vtu");
        write_atomic(&p, b"old").unwrap();
        let r: Result<(), io::Error> = write_atomic_with(&p, |tmp| {
            fs::write(tmp, b"half")?;
            Err(io::Error::other("writer failed"))
        });
        assert!(r.is_err());
        assert_eq!(fs::read(&p).unwrap(), b"old");
        assert!(leftovers(&d).is_empty());
        // A writer that "succeeds" without producing a file is an error, too.
        let r: Result<(), io::Error> = write_atomic_with(&p, |_| Ok(()));
        assert!(r.is_err());
        assert_eq!(fs::read(&p).unwrap(), b"old");
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn missing_folder_is_an_error() {
        let d = temp_dir("missing");
        let p = d.join("no/such/folder/x.csv");
        assert!(write_atomic(&p, b"x").is_err());
        fs::remove_dir_all(&d).unwrap();
    }
}
