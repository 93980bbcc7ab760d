//! Writing the files the tools produce, so that a failure leaves the target
//! as it was and nothing but the target is ever touched.
//!
//! The contents go to a temporary file beside the target, created
//! exclusively under an unpredictable name (a file planted in advance is
//! never written through), then renamed over the target. A target that is a
//! symbolic link is written through: the file it points to is replaced, the
//! link stays. A target that exists but is not a regular file (a device, a
//! folder, a pipe) is refused. A replaced file keeps its permissions and,
//! where the process may set them, its owner.

use std::collections::hash_map::RandomState;
use std::hash::{BuildHasher, Hasher};
use std::io::{Error, ErrorKind, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The temporaries of the files being written, for [`remove_pending`].
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Removes the temporary of every file being written and not yet committed
/// or dropped: what a signal handler calls before the process exits (an
/// interrupted `projdyn simulate` left a hidden `.series.csv.*.tmp` of
/// tens of MB in the user's folder), since exiting runs no destructors.
pub fn remove_pending() {
    let pending = match PENDING.lock() {
        Ok(guard) => guard,
        Err(poisoned) => poisoned.into_inner(),
    };
    for temporary in pending.iter() {
        let _ = std::fs::remove_file(temporary);
    }
}

fn track(temporary: &Path, pending: bool) {
    let mut list = match PENDING.lock() {
        Ok(guard) => guard,
        Err(poisoned) => poisoned.into_inner(),
    };
    if pending {
        list.push(temporary.to_path_buf());
    } else if let Some(i) = list.iter().position(|p| p == temporary) {
        list.swap_remove(i);
    }
}

/// Writes `contents` to `path` atomically.
///
/// # Errors
/// Any I/O failure, or a target that is not a regular file; the target is
/// then left as it was and no temporary file remains.
pub fn write_atomically(path: &Path, contents: impl AsRef<[u8]>) -> std::io::Result<()> {
    let mut file = AtomicFile::create(path)?;
    file.write_all(contents.as_ref())?;
    file.commit()
}

/// A file written in pieces that appears at its path whole, or not at all:
/// written into the temporary, renamed over the target by [`commit`](AtomicFile::commit);
/// dropped uncommitted, it leaves the target as it was.
#[derive(Debug)]
pub struct AtomicFile {
    temporary: PathBuf,
    target: PathBuf,
    file: Option<std::fs::File>,
    existing: Option<std::fs::Metadata>,
}

impl AtomicFile {
    /// Starts writing `path`.
    ///
    /// # Errors
    /// The target exists and is not a regular file, or the temporary cannot
    /// be created.
    pub fn create(path: &Path) -> std::io::Result<AtomicFile> {
        let target = through_links(path)?;
        let existing = match std::fs::metadata(&target) {
            Ok(metadata) if metadata.is_file() => Some(metadata),
            Ok(_) => {
                return Err(Error::new(
                    ErrorKind::InvalidInput,
                    "it is not a regular file; refusing to replace it",
                ))
            }
            Err(e) if e.kind() == ErrorKind::NotFound => None,
            Err(e) => return Err(e),
        };
        let directory = match target.parent() {
            Some(dir) if !dir.as_os_str().is_empty() => dir.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let (temporary, file) = create_temporary(&directory, &name)?;
        track(&temporary, true);
        Ok(AtomicFile {
            temporary,
            target,
            file: Some(file),
            existing,
        })
    }

    /// Puts the written file in place of the target, keeping a replaced
    /// file's permissions (and its owner, where the process may set it).
    ///
    /// # Errors
    /// Any I/O failure; the target is then left as it was.
    pub fn commit(mut self) -> std::io::Result<()> {
        let Some(file) = self.file.take() else {
            return Err(Error::other("the file was already committed"));
        };
        let result = (|| {
            if let Some(metadata) = &self.existing {
                file.set_permissions(metadata.permissions())?;
                #[cfg(unix)]
                {
                    use std::os::unix::fs::MetadataExt;
                    // Only a privileged process may give a file away; others keep theirs.
                    let _ = std::os::unix::fs::fchown(
                        &file,
                        Some(metadata.uid()),
                        Some(metadata.gid()),
                    );
                }
            }
            file.sync_all()?;
            std::fs::rename(&self.temporary, &self.target)
        })();
        if result.is_err() {
            let _ = std::fs::remove_file(&self.temporary);
        }
        track(&self.temporary, false);
        result
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match &mut self.file {
            Some(file) => file.write(buf),
            None => Err(Error::other("the file was already committed")),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.file {
            Some(file) => file.flush(),
            None => Ok(()),
        }
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.file.take().is_some() {
            let _ = std::fs::remove_file(&self.temporary);
            track(&self.temporary, false);
        }
    }
}

/// The file a path names, through any symbolic links (a dangling link names
/// the file it would point to).
fn through_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut current = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&current) {
            Ok(metadata) if metadata.file_type().is_symlink() => {
                let link = std::fs::read_link(&current)?;
                current = match current.parent() {
                    Some(parent) if link.is_relative() => parent.join(link),
                    _ => link,
                };
            }
            Ok(_) => return Ok(current),
            Err(e) if e.kind() == ErrorKind::NotFound => return Ok(current),
            Err(e) => return Err(e),
        }
    }
    Err(Error::new(
        ErrorKind::InvalidInput,
        "too many levels of symbolic links",
    ))
}

/// A new file `.name.<random>.tmp` in `directory`, created exclusively.
fn create_temporary(directory: &Path, name: &str) -> std::io::Result<(PathBuf, std::fs::File)> {
    let mut last = None;
    for attempt in 0u64..16 {
        let mut hasher = RandomState::new().build_hasher();
        hasher.write_u64(attempt);
        hasher.write_u32(std::process::id());
        if let Ok(now) = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH) {
            hasher.write_u128(now.as_nanos());
        }
        let path = directory.join(format!(".{name}.{:016x}.tmp", hasher.finish()));
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&path)
        {
            Ok(file) => return Ok((path, file)),
            Err(e) if e.kind() == ErrorKind::AlreadyExists => last = Some(e),
            Err(e) => return Err(e),
        }
    }
    Err(last.unwrap_or_else(|| Error::other("no temporary file could be created")))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scratch::Scratch;

    fn scratch(tag: &str) -> Scratch {
        Scratch::new(&format!("output-{tag}"))
    }

    #[test]
    fn a_symlink_is_written_through_and_stays_a_link() {
        let dir = scratch("link");
        let victim = dir.join("target.rs");
        std::fs::write(&victim, "old").unwrap_or_default();
        let link = dir.join("link.rs");
        #[cfg(unix)]
        {
            let _ = std::os::unix::fs::symlink(&victim, &link);
            assert!(write_atomically(&link, "new").is_ok());
            assert!(std::fs::symlink_metadata(&link).is_ok_and(|m| m.file_type().is_symlink()));
            assert_eq!(std::fs::read_to_string(&victim).unwrap_or_default(), "new");
        }
    }

    /// A link planted where a predictable temporary name would be is never
    /// written through.
    #[cfg(unix)]
    #[test]
    fn a_planted_temporary_is_not_written_through() {
        let dir = scratch("planted");
        let victim = dir.join("victim");
        std::fs::write(&victim, "precious").unwrap_or_default();
        let target = dir.join("o2.rs");
        for name in [
            format!(".o2.rs.{}.tmp", std::process::id()),
            ".o2.rs.tmp".to_string(),
        ] {
            let _ = std::os::unix::fs::symlink(&victim, dir.join(name));
        }
        assert!(write_atomically(&target, "generated").is_ok());
        assert_eq!(
            std::fs::read_to_string(&victim).unwrap_or_default(),
            "precious"
        );
        assert!(std::fs::symlink_metadata(&target).is_ok_and(|m| m.is_file()));
        assert_eq!(
            std::fs::read_to_string(&target).unwrap_or_default(),
            "generated"
        );
    }

    #[test]
    fn a_streamed_file_appears_whole_on_commit_and_not_at_all_when_dropped() {
        let dir = scratch("stream");
        let target = dir.join("series.csv");
        std::fs::write(&target, "previous").unwrap_or_default();
        if let Ok(mut file) = AtomicFile::create(&target) {
            let _ = file.write_all(b"half a ");
            assert_eq!(
                std::fs::read_to_string(&target).unwrap_or_default(),
                "previous"
            );
            drop(file);
        }
        assert_eq!(
            std::fs::read_to_string(&target).unwrap_or_default(),
            "previous"
        );
        let streamed = AtomicFile::create(&target).and_then(|mut file| {
            file.write_all(b"row 1\n")?;
            file.write_all(b"row 2\n")?;
            file.commit()
        });
        assert!(streamed.is_ok());
        assert_eq!(
            std::fs::read_to_string(&target).unwrap_or_default(),
            "row 1\nrow 2\n"
        );
        let left = std::fs::read_dir(&dir)
            .map(|d| d.count())
            .unwrap_or_default();
        assert_eq!(left, 1);
    }

    #[test]
    fn what_is_not_a_regular_file_is_refused_and_left_alone() {
        let dir = scratch("device");
        let error = write_atomically(&dir, "x").err();
        assert!(error.is_some_and(|e| e.to_string().contains("not a regular file")));
        assert!(dir.is_dir());
        let full = Path::new("/dev/full");
        if full.exists() {
            assert!(write_atomically(full, "x").is_err());
            assert!(!std::fs::metadata(full).is_ok_and(|m| m.is_file()));
        }
    }

    #[cfg(unix)]
    #[test]
    fn a_replaced_file_keeps_its_permissions_and_no_temporary_remains() {
        use std::os::unix::fs::PermissionsExt;
        let dir = scratch("mode");
        let target = dir.join("out.rs");
        std::fs::write(&target, "old").unwrap_or_default();
        let _ = std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o600));
        assert!(write_atomically(&target, "new").is_ok());
        let mode = std::fs::metadata(&target).map(|m| m.permissions().mode() & 0o777);
        assert_eq!(mode.ok(), Some(0o600));
        let left: Vec<_> = std::fs::read_dir(&dir)
            .map(|entries| {
                entries
                    .filter_map(|e| e.ok())
                    .map(|e| e.file_name())
                    .collect()
            })
            .unwrap_or_default();
        assert_eq!(left.len(), 1, "{left:?}");
    }
}
