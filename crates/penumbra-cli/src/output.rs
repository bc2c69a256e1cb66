//! Atomic output, so a failure never leaves a half-written result.
//!
//! * [`write_atomic`] writes one file: to a temporary file beside the target,
//!   then renamed over it. A symlink is followed (its target is replaced, the
//!   link stays); a device, FIFO or other non-regular, non-directory file is
//!   written through (opened and written directly: `-o /dev/null` discards).
//! * [`AtomicDir`] writes a directory of files: into a temporary directory
//!   beside the target, renamed into place on [`AtomicDir::commit`].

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

/// Whether `rel` (relative to an output directory) is one of `files`, one
/// of the directories `dirs`, or a `receiver-NNNN.svg` or `.png` inside one:
/// what `mesh` and `interpolate` own in the directory they replace.
pub fn is_receivers_output(rel: &Path, files: &[&str], dirs: &[&str]) -> bool {
    let name = rel.to_string_lossy();
    dirs.contains(&name.as_ref())
        || files.contains(&name.as_ref())
        || dirs.iter().any(|dir| {
            rel.parent() == Some(Path::new(dir))
                && rel.file_name().and_then(|n| n.to_str()).is_some_and(|n| {
                    n.starts_with("receiver-") && (n.ends_with(".svg") || n.ends_with(".png"))
                })
        })
}

/// A directory of outputs written atomically: files go into a temporary
/// directory `.<name>.tmp-<pid>` beside the target; [`AtomicDir::commit`]
/// moves an existing target aside, renames the temporary directory into place
/// and removes the old one. Dropped without a commit (an error or a panic),
/// the temporary directory is removed and the target is left as it was.
///
/// An existing target directory is replaced only if it is empty or holds
/// nothing but what the command itself writes (`owned` says which relative
/// paths those are), so re-running a command replaces its earlier output and
/// a directory of other files is never deleted. A symlink target is followed
/// (the directory it names is replaced, the link stays); a target that is a
/// file is refused.
pub struct AtomicDir {
    target: PathBuf,
    real: PathBuf,
    tmp: PathBuf,
    /// The first missing ancestor created for the target, removed on failure.
    created: Option<PathBuf>,
    committed: bool,
}

impl AtomicDir {
    /// Prepare to write the directory `target` (its missing parents are
    /// created). `owned` tells whether a path relative to the target is one the
    /// command writes.
    pub fn create(target: &Path, owned: &dyn Fn(&Path) -> bool) -> Result<AtomicDir> {
        let cannot = |why: String| {
            anyhow::anyhow!(
                "{}: cannot create the output directory: {why}",
                target.display()
            )
        };
        let real = follow_links(target)?;
        match std::fs::metadata(&real) {
            Ok(m) if m.is_dir() => {
                if let Some(other) = foreign_entry(&real, Path::new(""), owned)
                    .map_err(|e| cannot(format!("cannot list it: {e}")))?
                {
                    return Err(cannot(format!(
                        "it exists and holds '{}', which this command does not write; remove it or choose another directory",
                        other.display()
                    )));
                }
            }
            Ok(_) => return Err(cannot("a file of that name exists".into())),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(cannot(e.to_string())),
        }
        let parent = parent_of(&real).to_path_buf();
        let mut created = None;
        if !parent.exists() {
            let mut first = parent.clone();
            while let Some(p) = first.parent().filter(|p| !p.as_os_str().is_empty()) {
                if p.exists() {
                    break;
                }
                first = p.to_path_buf();
            }
            std::fs::create_dir_all(&parent)
                .map_err(|e| cannot(format!("cannot create '{}': {e}", parent.display())))?;
            created = Some(first);
        }
        let tmp = sibling(&real, "tmp")?;
        let dir = AtomicDir {
            target: target.to_path_buf(),
            real,
            tmp,
            created,
            committed: false,
        };
        // A leftover of an earlier run that died with the same process id.
        let _ = std::fs::remove_dir_all(&dir.tmp);
        // On failure, dropping `dir` removes the parents created above.
        std::fs::create_dir(&dir.tmp)
            .map_err(|e| cannot(format!("cannot create '{}': {e}", dir.tmp.display())))?;
        Ok(dir)
    }

    /// Write `bytes` to `relative` inside the directory (parents created).
    /// Errors name the file's final path.
    pub fn write(&self, relative: &str, bytes: &[u8]) -> Result<()> {
        self.write_with(relative, |w| w.write_all(bytes))
    }

    /// Write `relative` inside the directory (parents created) by streaming
    /// it through `fill`, buffered: a large document is never held whole.
    /// Errors name the file's final path.
    pub fn write_with(
        &self,
        relative: &str,
        fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    ) -> Result<()> {
        let path = self.tmp.join(relative);
        let shown = self.target.join(relative);
        let result = (|| -> std::io::Result<()> {
            if let Some(p) = path.parent() {
                std::fs::create_dir_all(p)?;
            }
            let mut w = std::io::BufWriter::new(std::fs::File::create(&path)?);
            fill(&mut w)?;
            w.into_inner().map_err(|e| e.into_error())?.sync_all()
        })();
        result.with_context(|| format!("{}: cannot write", shown.display()))
    }

    /// Move the written directory into place, replacing an earlier one.
    pub fn commit(mut self) -> Result<()> {
        let fail = |e: std::io::Error| {
            anyhow::anyhow!(
                "{}: cannot move the output directory into place: {e}",
                self.target.display()
            )
        };
        let old = sibling(&self.real, "old")?;
        let had_old = self.real.exists();
        if had_old {
            let _ = std::fs::remove_dir_all(&old);
            std::fs::rename(&self.real, &old).map_err(fail)?;
        }
        if let Err(e) = std::fs::rename(&self.tmp, &self.real) {
            if had_old {
                let _ = std::fs::rename(&old, &self.real);
            }
            return Err(fail(e));
        }
        self.committed = true;
        if had_old {
            std::fs::remove_dir_all(&old).with_context(|| {
                format!(
                    "{}: written, but the earlier output moved to '{}' could not be removed",
                    self.target.display(),
                    old.display()
                )
            })?;
        }
        Ok(())
    }
}

impl Drop for AtomicDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.tmp);
            if let Some(c) = self.created.take() {
                let _ = std::fs::remove_dir_all(c);
            }
        }
    }
}

/// The first entry under `dir` (relative path `rel`) that `owned` does not
/// accept, if any.
fn foreign_entry(
    dir: &Path,
    rel: &Path,
    owned: &dyn Fn(&Path) -> bool,
) -> std::io::Result<Option<PathBuf>> {
    for entry in std::fs::read_dir(dir.join(rel))? {
        let entry = entry?;
        let r = rel.join(entry.file_name());
        if !owned(&r) {
            return Ok(Some(r));
        }
        if entry.file_type()?.is_dir() {
            if let Some(f) = foreign_entry(dir, &r, owned)? {
                return Ok(Some(f));
            }
        }
    }
    Ok(None)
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

/// Write each `(stem, drawing)` into `out` as `stem.svg` and, if `png`,
/// `stem.png` (rasterised on all cores). Errors name the file.
pub fn write_drawings(
    out: &AtomicDir,
    drawings: &[(String, penumbra::export::drawing::Drawing)],
    png: bool,
) -> Result<()> {
    use rayon::prelude::*;
    let pngs: Vec<Option<Vec<u8>>> = drawings
        .par_iter()
        .map(|(stem, d)| {
            png.then(|| d.png())
                .transpose()
                .map_err(|e| anyhow::anyhow!("{stem}.png: cannot draw: {e}"))
        })
        .collect::<Result<_>>()?;
    for ((stem, d), png) in drawings.iter().zip(pngs) {
        out.write(&format!("{stem}.svg"), d.svg().as_bytes())?;
        if let Some(bytes) = png {
            out.write(&format!("{stem}.png"), &bytes)?;
        }
    }
    Ok(())
}
