//! Writing the user's files without losing any: every write goes to a
//! temporary file in the target's folder and is renamed over the target,
//! so an interrupted write leaves the old file whole; an existing file is
//! replaced only when the caller says so.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Why a write did not happen.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The file exists and replacing it was not allowed.
    #[error("{0} exists (use --force to replace it)")]
    Exists(PathBuf),
    /// The file system refused.
    #[error("{path}: cannot write: {err}")]
    Io {
        /// Where.
        path: PathBuf,
        /// Why.
        err: std::io::Error,
    },
}

/// Write `bytes` to `path` atomically (a temporary file in the same folder,
/// synced, then renamed over `path`); refuse when `path` exists unless
/// `replace`. Creates missing folders.
pub fn write(path: &Path, bytes: &[u8], replace: bool) -> Result<(), WriteError> {
    if !replace && path.exists() {
        return Err(WriteError::Exists(path.to_path_buf()));
    }
    let io = |err| WriteError::Io {
        path: path.to_path_buf(),
        err,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(io)?;
    let name = path
        .file_name()
        .map_or_else(|| "file".into(), |n| n.to_string_lossy().into_owned());
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}

/// The first of `NAME-2.EXT`, `NAME-3.EXT`, ... beside `path` that does not
/// exist (`path` itself when it does not).
pub fn free_name(path: &Path) -> PathBuf {
    if !path.exists() {
        return path.to_path_buf();
    }
    let stem = path
        .file_stem()
        .map_or_else(|| "file".into(), |s| s.to_string_lossy().into_owned());
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    let dir = path.parent().unwrap_or(Path::new(""));
    (2u32..)
        .map(|k| dir.join(format!("{stem}-{k}{ext}")))
        .find(|p| !p.exists())
        .unwrap_or_else(|| path.to_path_buf())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_replace_only_when_asked_and_leave_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("sub").join("x.toml");
        write(&p, b"one", false).unwrap();
        assert!(matches!(
            write(&p, b"two", false),
            Err(WriteError::Exists(_))
        ));
        assert_eq!(std::fs::read(&p).unwrap(), b"one");
        write(&p, b"two", true).unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        let left: Vec<_> = std::fs::read_dir(p.parent().unwrap()).unwrap().collect();
        assert_eq!(left.len(), 1, "no temporary file left");
        assert_eq!(free_name(&p), dir.path().join("sub").join("x-2.toml"));
        std::fs::write(dir.path().join("sub").join("x-2.toml"), "").unwrap();
        assert_eq!(free_name(&p), dir.path().join("sub").join("x-3.toml"));
    }
}
