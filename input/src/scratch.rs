//! A folder of one test's own under the system's temporary folder, empty
//! when made and removed, with what is in it, when dropped: the tests run
//! in parallel and leave nothing behind, whether they pass or fail.

use std::path::{Path, PathBuf};

/// The folder `projdyn-{tag}-{process}`.
pub(crate) struct Scratch(PathBuf);

impl Scratch {
    /// An empty folder for the test named by `tag` (one tag per test).
    pub(crate) fn new(tag: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("projdyn-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let _ = std::fs::create_dir_all(&dir);
        Scratch(dir)
    }

    /// The file `name` in the folder, written with `text`.
    pub(crate) fn written(&self, name: &str, text: impl AsRef<[u8]>) -> PathBuf {
        let path = self.0.join(name);
        let _ = std::fs::write(&path, text);
        path
    }
}

impl std::ops::Deref for Scratch {
    type Target = Path;

    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}
