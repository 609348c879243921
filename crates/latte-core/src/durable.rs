//! Durable writes: every file latte writes goes through here, so a crash, a kill or a full disk
//! leaves either the old file or the new one, never half of one, and no output replaces an input.
//!
//! The bytes go to a temporary file in the target's folder, are flushed to disk (fsync), and
//! the temporary file is renamed over the target; the folder is then synced so the rename itself
//! survives a power loss. A symbolic link is followed (the file it points at is replaced, the
//! link stays), and a read-only target is refused rather than silently replaced.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};

/// Writes `bytes` to `path` durably.
pub fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    write_with(path, |w| w.write_all(bytes).map_err(Into::into))
}

/// Writes what `fill` produces to `path` durably (for large outputs written piece by piece).
pub fn write_with(path: &Path, fill: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    let staged = Staged::new(path)?;
    let written = (|| -> Result<()> {
        let file = File::create(staged.path())
            .with_context(|| format!("cannot create {}", staged.path().display()))?;
        let mut w = BufWriter::new(file);
        fill(&mut w)?;
        w.into_inner()
            .map_err(|e| e.into_error())
            .with_context(|| format!("cannot write {}", staged.target().display()))?;
        Ok(())
    })();
    written
        .and_then(|()| staged.commit())
        .with_context(|| format!("{}: nothing was changed", path.display()))
}

/// A temporary file beside the file it will replace, for writers that produce the file
/// themselves (a model, a recording, a download). It is removed unless committed, so a failure
/// at any point leaves the target as it was and no stray file behind.
pub struct Staged {
    path: PathBuf,
    target: PathBuf,
    committed: bool,
}

impl Staged {
    /// Stages a write to `path` (resolved as by [`resolve`]).
    pub fn new(path: &Path) -> Result<Self> {
        let target = resolve(path)?;
        Ok(Self {
            path: temporary_path(&target),
            target,
            committed: false,
        })
    }

    /// Where to write.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The file it will replace.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Syncs the written file to disk, renames it over the target and syncs the folder.
    pub fn commit(mut self) -> Result<()> {
        File::open(&self.path)
            .and_then(|f| f.sync_all())
            .with_context(|| format!("cannot write {} to disk", self.target.display()))?;
        std::fs::rename(&self.path, &self.target)
            .with_context(|| format!("cannot replace {}", self.target.display()))?;
        self.committed = true;
        sync_folder(&self.target);
        Ok(())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

/// The file a write to `path` replaces: the target of a symbolic link, checked writable.
pub fn resolve(path: &Path) -> Result<PathBuf> {
    if path.as_os_str().is_empty() {
        bail!("an output path is empty");
    }
    let target = match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => std::fs::canonicalize(path)
            .with_context(|| format!("{}: the link points nowhere", path.display()))?,
        _ => path.to_path_buf(),
    };
    match std::fs::metadata(&target) {
        Ok(m) if m.is_dir() => bail!("{} is a folder; name a file to write", target.display()),
        Ok(m) if m.permissions().readonly() => bail!(
            "{} is read-only; make it writable or write somewhere else",
            target.display()
        ),
        _ => {}
    }
    if let Some(dir) = target.parent().filter(|d| !d.as_os_str().is_empty())
        && !dir.is_dir()
    {
        bail!(
            "{}: the folder {} does not exist",
            target.display(),
            dir.display()
        );
    }
    Ok(target)
}

/// A temporary file beside `target` (same folder, so the rename cannot cross file systems),
/// unique to this process and call, so concurrent writers never share one.
fn temporary_path(target: &Path) -> PathBuf {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "latte".into());
    target.with_file_name(format!(".{name}.tmp-{}-{n}", std::process::id()))
}

/// Fails when `output` is the same file as any of `inputs` (an output never replaces an input).
pub fn refuse_overwrite(output: &Path, inputs: &[&Path], flag: &str) -> Result<()> {
    let Ok(out) = std::fs::canonicalize(output) else {
        return Ok(()); // does not exist yet
    };
    for input in inputs {
        if std::fs::canonicalize(input).is_ok_and(|i| i == out) {
            bail!(
                "{flag} {} is also an input; write the output to another file",
                output.display()
            );
        }
    }
    Ok(())
}

/// The SHA-256 of a file, as lowercase hex.
pub fn sha256_file(path: &Path) -> Result<String> {
    use sha2::{Digest, Sha256};
    use std::io::Read;
    let mut f = File::open(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut h = Sha256::new();
    let mut buf = vec![0u8; 1 << 16];
    loop {
        let n = f.read(&mut buf)?;
        if n == 0 {
            break;
        }
        h.update(&buf[..n]);
    }
    Ok(format!("{:x}", h.finalize()))
}

/// Makes a finished rename durable; where a folder cannot be opened or synced (some file
/// systems), the rename has still happened.
fn sync_folder(path: &Path) {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_the_file_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        write(&p, b"one").unwrap();
        write(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "a temporary file was left behind");
    }

    #[test]
    fn a_failed_fill_keeps_the_old_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        write(&p, b"good").unwrap();
        let err = write_with(&p, |w| {
            w.write_all(b"half")?;
            bail!("disk full")
        })
        .unwrap_err();
        assert!(
            format!("{err:#}").contains("nothing was changed"),
            "{err:#}"
        );
        assert_eq!(std::fs::read(&p).unwrap(), b"good");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn a_staged_file_replaces_its_target_only_when_committed() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("m.bin");
        std::fs::write(&target, b"old").unwrap();
        let staged = Staged::new(&target).unwrap();
        std::fs::write(staged.path(), b"half").unwrap();
        drop(staged); // a writer that failed half way
        assert_eq!(std::fs::read(&target).unwrap(), b"old");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "the partial file stayed"
        );
        let staged = Staged::new(&target).unwrap();
        std::fs::write(staged.path(), b"new").unwrap();
        staged.commit().unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn concurrent_writers_never_share_a_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("shared.txt");
        std::thread::scope(|s| {
            for k in 0..8u8 {
                let p = &p;
                s.spawn(move || {
                    for _ in 0..20 {
                        write(p, &[k; 4096]).unwrap();
                    }
                });
            }
        });
        // Whole: one writer's bytes, never a mix or a cut.
        let bytes = std::fs::read(&p).unwrap();
        assert_eq!(bytes.len(), 4096);
        assert!(bytes.iter().all(|b| *b == bytes[0]));
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn a_symlink_stays_a_symlink() {
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.txt");
        let link = dir.path().join("link.txt");
        std::fs::write(&real, b"old").unwrap();
        std::os::unix::fs::symlink(&real, &link).unwrap();
        write(&link, b"new").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read(&real).unwrap(), b"new");
    }

    #[test]
    fn read_only_targets_folders_and_missing_folders_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("ro.txt");
        std::fs::write(&p, b"keep").unwrap();
        let mut perm = std::fs::metadata(&p).unwrap().permissions();
        perm.set_readonly(true);
        std::fs::set_permissions(&p, perm).unwrap();
        let err = write(&p, b"x").unwrap_err();
        assert!(format!("{err:#}").contains("read-only"), "{err:#}");
        assert_eq!(std::fs::read(&p).unwrap(), b"keep");
        assert!(format!("{:#}", write(dir.path(), b"x").unwrap_err()).contains("is a folder"));
        let missing = dir.path().join("no/such/dir/f.txt");
        assert!(format!("{:#}", write(&missing, b"x").unwrap_err()).contains("does not exist"));
    }

    #[test]
    fn an_output_that_is_an_input_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let scene = dir.path().join("s.ron");
        std::fs::write(&scene, b"scene").unwrap();
        let same = dir.path().join(".").join("s.ron");
        assert!(refuse_overwrite(&same, &[&scene], "--out").is_err());
        assert!(refuse_overwrite(&dir.path().join("r.json"), &[&scene], "--out").is_ok());
    }
}
