//! Every output file is written whole or not at all.
//!
//! [`write_atomic`] writes into a temporary file in the target's directory,
//! flushes it and syncs it to disk (so a full disk is an error here, not a
//! short file later), then renames it over the target. A failure at any
//! step, or a kill before the rename, leaves the old file as it was; the
//! error names the target. A target that exists and is not a regular file
//! (`/dev/null`, a pipe) is written directly, since it cannot be replaced.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use anyhow::{bail, Context, Result};

/// Writes `path` through `write`, atomically (see the module docs); a
/// temporary of `path` that an interrupted run left is removed first.
pub fn write_atomic<T>(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> Result<T>,
) -> Result<T> {
    write_atomic_with(path, true, write)
}

/// Whether `file` is one of our temporaries of the file `name`:
/// `.NAME.XXXXXX.tmp`, six letters or digits in the middle.
pub fn is_temporary_of(file: &str, name: &str) -> bool {
    file.strip_prefix('.')
        .and_then(|f| f.strip_prefix(name))
        .and_then(|f| f.strip_prefix('.'))
        .and_then(|f| f.strip_suffix(".tmp"))
        .is_some_and(|mid| mid.len() == 6 && mid.bytes().all(|b| b.is_ascii_alphanumeric()))
}

/// Removes the temporaries in `dir` of the files `is_ours` names that
/// are over a minute old (younger ones may be another run's, still
/// writing).
pub fn remove_stale_temporaries(dir: &Path, is_ours: impl Fn(&str) -> bool) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let minute_ago = std::time::SystemTime::now() - std::time::Duration::from_secs(60);
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        let old = entry
            .metadata()
            .and_then(|m| m.modified())
            .is_ok_and(|t| t < minute_ago);
        if old && is_ours(name) {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// [`write_atomic`], with `clean` saying whether to look for stale
/// temporaries (a sequence of frames looks once, not per frame).
pub fn write_atomic_with<T>(
    path: &Path,
    clean: bool,
    write: impl FnOnce(&mut BufWriter<File>) -> Result<T>,
) -> Result<T> {
    let context = || format!("cannot write {}", path.display());
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
        let mut w = BufWriter::new(File::create(path).with_context(context)?);
        let value = write(&mut w).with_context(context)?;
        w.flush().with_context(context)?;
        return Ok(value);
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    let prefix = format!(".{name}.");
    if clean {
        remove_stale_temporaries(dir, |f| is_temporary_of(f, &name));
    }
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    if let Some(p) = permissions(path) {
        builder.permissions(p);
    }
    if !dir.is_dir() {
        anyhow::bail!(
            "cannot write {}: the directory {} does not exist",
            path.display(),
            dir.display()
        );
    }
    // tempfile's error names the temporary file; the user named the target.
    let tmp = builder
        .tempfile_in(dir)
        .map_err(|e| {
            let os = e
                .get_ref()
                .and_then(|inner| inner.source())
                .and_then(|s| s.downcast_ref::<std::io::Error>())
                .and_then(std::io::Error::raw_os_error);
            match os {
                Some(code) => std::io::Error::from_raw_os_error(code),
                None => std::io::Error::new(e.kind(), e.kind().to_string()),
            }
        })
        .with_context(context)?;
    let (file, tmp_path) = tmp.into_parts();
    let mut w = BufWriter::new(file);
    let value = write(&mut w).with_context(context)?;
    let file = w
        .into_inner()
        .map_err(|e| e.into_error())
        .with_context(context)?;
    file.sync_all().with_context(context)?;
    drop(file);
    tmp_path
        .persist(path)
        .map_err(|e| e.error)
        .with_context(context)?;
    Ok(value)
}

/// The permissions of the file being replaced, or those of a new file
/// (read and write for all, less the umask, as `File::create` gives;
/// tempfile's own default is owner-only).
fn permissions(path: &Path) -> Option<std::fs::Permissions> {
    if let Ok(m) = std::fs::metadata(path) {
        return Some(m.permissions());
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        Some(std::fs::Permissions::from_mode(0o666))
    }
    #[cfg(not(unix))]
    None
}

/// Writes `bytes` to `path`, atomically.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic(path, |w| Ok(w.write_all(bytes)?))
}

/// Writes `files` (name, text) into `dir`, creating it; unless `force`,
/// refuses before writing anything when one of them exists. Returns the
/// paths written, one per line.
pub fn write_files<B: AsRef<[u8]>>(dir: &Path, files: &[(&str, B)], force: bool) -> Result<String> {
    if !force {
        let existing: Vec<String> = files
            .iter()
            .map(|(name, _)| dir.join(name))
            .filter(|p| p.exists())
            .map(|p| p.display().to_string())
            .collect();
        if !existing.is_empty() {
            bail!(
                "{} already exist(s): {}; pass --force to overwrite",
                existing.len(),
                existing.join(", ")
            );
        }
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the directory {}", dir.display()))?;
    let mut written = String::new();
    for (name, text) in files {
        let path = dir.join(name);
        write_bytes(&path, text.as_ref())?;
        written.push_str(&format!("{}\n", path.display()));
    }
    Ok(written)
}

/// Creates the output directory `dir` (and its parents) if missing; an
/// existing file or device there is named as such (`figures --out
/// /dev/full` said "File exists").
pub fn out_dir(dir: &Path) -> Result<()> {
    if dir.exists() && !dir.is_dir() {
        anyhow::bail!(
            "--out {}: exists and is not a directory; --out takes a directory (created if missing)",
            dir.display()
        );
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the output directory {}", dir.display()))
}
