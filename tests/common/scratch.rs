//! Scratch folders: one per test, removed when the test passes and kept (its path printed)
//! when it fails, for inspection.

use std::ops::Deref;
use std::path::{Path, PathBuf};

use super::design::Design;

/// A fresh, empty folder in the temporary directory, unique to this test binary, process and
/// tag; removed at drop unless the thread is panicking.
pub struct Scratch(PathBuf);

impl Scratch {
    pub fn new(tag: &str) -> Scratch {
        let dir = std::env::temp_dir().join(format!(
            "lce-{}-{}-{tag}",
            env!("CARGO_CRATE_NAME"),
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    /// `text` written to the file `name` in the folder; its path.
    pub fn write(&self, name: &str, text: &str) -> PathBuf {
        let f = self.0.join(name);
        if let Some(parent) = f.parent() {
            std::fs::create_dir_all(parent).unwrap();
        }
        std::fs::write(&f, text).unwrap();
        f
    }

    /// `design` written to the file `name` in the folder; its path.
    pub fn design(&self, name: &str, design: &Design) -> PathBuf {
        self.write(name, &design.text())
    }
}

impl Deref for Scratch {
    type Target = Path;

    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if std::thread::panicking() {
            eprintln!("test outputs kept in {}", self.0.display());
        } else {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}
