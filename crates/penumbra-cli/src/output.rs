//! Atomic output, so a failure never leaves a half-written result.
//!
//! [`write_atomic`] writes one file: to a temporary file beside the target,
//! then renamed over it. A symlink is followed (its target is replaced, the
//! link stays); a device, FIFO or other non-regular, non-directory file is
//! written through (opened and written directly: `-o /dev/null` discards).

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

/// The directory holding `path` (`.` for a bare file name).
fn parent_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// `path` with every symlink in its last component followed (not canonicalised:
/// the link's own directory is kept, a dangling link gives the path it names).
fn follow_links(path: &Path) -> Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let target = std::fs::read_link(&p)
                    .with_context(|| format!("{}: cannot read the symlink", path.display()))?;
                p = if target.is_absolute() {
                    target
                } else {
                    parent_of(&p).join(target)
                };
            }
            _ => return Ok(p),
        }
    }
    bail!(
        "{}: cannot write: too many levels of symbolic links",
        path.display()
    )
}

/// A temporary name beside `path`: `.<name>.<tag>-<pid>`.
fn sibling(path: &Path, tag: &str) -> Result<PathBuf> {
    let name = path
        .file_name()
        .with_context(|| format!("{}: not a file path", path.display()))?;
    Ok(parent_of(path).join(format!(
        ".{}.{tag}-{}",
        name.to_string_lossy(),
        std::process::id()
    )))
}

/// Where the bytes for an output path go.
enum Target {
    /// A regular file (or none yet): replaced atomically.
    Regular(PathBuf),
    /// A device, FIFO or other non-regular file: written through.
    Through(PathBuf),
}

/// Resolve an output path and check that it can be written (a missing
/// directory, a directory as target and unreadable links are errors).
fn target(path: &Path) -> Result<Target> {
    let real = follow_links(path)?;
    match std::fs::metadata(&real) {
        Ok(m) if m.is_file() => {}
        Ok(m) if m.is_dir() => bail!("{}: cannot write: it is a directory", path.display()),
        Ok(_) => return Ok(Target::Through(real)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => bail!("{}: cannot write: {e}", path.display()),
    }
    let dir = parent_of(&real);
    if !dir.is_dir() {
        bail!(
            "{}: cannot write: directory '{}' does not exist",
            path.display(),
            dir.display()
        );
    }
    Ok(Target::Regular(real))
}

/// Fail now, before any work, if `path` could not be written by [`write_atomic`].
pub fn check_writable(path: &Path) -> Result<()> {
    target(path).map(|_| ())
}

/// Write `bytes` to `path` atomically (see the module documentation for
/// symlinks and non-regular files). Errors name `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let real = match target(path)? {
        Target::Regular(real) => real,
        Target::Through(real) => {
            let result = std::fs::OpenOptions::new()
                .write(true)
                .open(&real)
                .and_then(|mut f| f.write_all(bytes).and_then(|_| f.flush()));
            return result.map_err(|e| {
                anyhow::anyhow!(
                    "{}: cannot write to this non-regular file: {e}",
                    path.display()
                )
            });
        }
    };
    let tmp = sibling(&real, "tmp")?;
    let result = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, &real)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        bail!("{}: cannot write: {e}", path.display());
    }
    Ok(())
}

/// Print a line to standard output; a closed pipe (`penumbra ... | head`) ends
/// the program quietly instead of panicking.
pub fn print(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}").and_then(|_| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        other => other.context("writing to standard output"),
    }
}
