//! Writing a file whole or not at all, the one way every writer of the workspace does it.
//!
//! A [`TempFile`] is a temporary sibling of its target, `.NAME.tmp-PID-N` in the same directory
//! (the same file system, so the rename is atomic; the process id and a per-process counter keep
//! concurrent writers of one target apart). It is created new (never an existing file) and
//! registered in [`crate::temp_files`] under the registry's lock, so a program stopped early
//! removes it; [`TempFile::commit`] flushes it, syncs it to disk and renames it over the target
//! under the same lock. Dropped without a commit (an error, a panic), it is removed and the
//! target is left as it was. [`commit_all`] renames several files under one lock, so they
//! appear together or not at all.

use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::temp_files;

/// Distinguishes the temporary files of one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// How many names [`TempFile::create`] tries when leftovers of an earlier process (killed, with
/// the same process id) hold the first ones.
const NAME_ATTEMPTS: usize = 64;

/// A file being written under a registered temporary name beside its target.
#[derive(Debug)]
pub struct TempFile {
    target: PathBuf,
    temp: PathBuf,
    /// The open file; `None` once it is closed (synced) for the rename.
    out: Option<BufWriter<File>>,
    /// Renamed over the target or discarded: nothing left for `Drop` to do.
    settled: bool,
}

impl TempFile {
    /// Creates the temporary sibling of `target` (registered first, created new).
    pub fn create(target: impl AsRef<Path>) -> io::Result<Self> {
        let target = target.as_ref().to_path_buf();
        let name =
            target.file_name().ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "the path names no file"))?;
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let mut options = OpenOptions::new();
        options.write(true).create_new(true);
        let mut attempt = 0;
        loop {
            let n = COUNTER.fetch_add(1, Ordering::Relaxed);
            let mut temp_name = std::ffi::OsString::from(".");
            temp_name.push(name);
            temp_name.push(format!(".tmp-{}-{n}", std::process::id()));
            let temp = dir.join(temp_name);
            match temp_files::create(&temp, &options) {
                Ok(file) => return Ok(Self { target, temp, out: Some(BufWriter::new(file)), settled: false }),
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists && attempt + 1 < NAME_ATTEMPTS => attempt += 1,
                Err(e) => return Err(e),
            }
        }
    }

    /// The path the file is renamed to.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The temporary path written meanwhile.
    pub fn temp_path(&self) -> &Path {
        &self.temp
    }

    /// Flushes what is buffered and returns the file's length so far (bytes).
    pub fn flushed_len(&mut self) -> io::Result<u64> {
        let out = self.out()?;
        out.flush()?;
        Ok(out.get_ref().metadata()?.len())
    }

    /// Writes the buffer out, syncs the file to disk and closes it (once).
    fn close(&mut self) -> io::Result<()> {
        if let Some(out) = self.out.take() {
            let file = out.into_inner().map_err(io::IntoInnerError::into_error)?;
            file.sync_all()?;
        }
        Ok(())
    }

    /// Syncs the file and renames it over the target (under the registry's lock). On an error
    /// the temporary file is removed and the target is left as it was.
    pub fn commit(mut self) -> io::Result<()> {
        self.close()?;
        temp_files::rename(&self.temp, &self.target)?;
        self.settled = true;
        Ok(())
    }

    /// As [`TempFile::commit`] without syncing to disk: every reader on this machine sees the
    /// whole file or none (the rename is atomic), but a power loss may lose it. For files read
    /// at once and then worthless, such as the planning service's plans (the sync costs
    /// milliseconds an answer does not have).
    pub fn commit_unsynced(mut self) -> io::Result<()> {
        if let Some(out) = self.out.take() {
            out.into_inner().map_err(io::IntoInnerError::into_error)?;
        }
        temp_files::rename(&self.temp, &self.target)?;
        self.settled = true;
        Ok(())
    }

    fn out(&mut self) -> io::Result<&mut BufWriter<File>> {
        self.out.as_mut().ok_or_else(|| io::Error::other("the temporary file is already closed"))
    }
}

impl Write for TempFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.out()?.write(buf)
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.out()?.write_all(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.out()?.flush()
    }
}

impl Seek for TempFile {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        self.out()?.seek(pos)
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if !self.settled {
            drop(self.out.take());
            temp_files::discard(&self.temp);
        }
    }
}

/// Writes `contents` to `path` whole or not at all (see [`TempFile`]).
pub fn write_atomic(path: &Path, contents: &[u8]) -> io::Result<()> {
    let mut file = TempFile::create(path)?;
    file.write_all(contents)?;
    file.commit()
}

/// As [`write_atomic`], not synced to disk ([`TempFile::commit_unsynced`]).
pub fn write_atomic_unsynced(path: &Path, contents: &[u8]) -> io::Result<()> {
    let mut file = TempFile::create(path)?;
    file.write_all(contents)?;
    file.commit_unsynced()
}

/// Syncs every file, then renames them all under one lock of the registry, so a program
/// stopped early sees all the renames or none. When one fails, the files already renamed are
/// removed again and the rest discarded: the targets appear together or not at all.
pub fn commit_all(mut files: Vec<TempFile>) -> io::Result<()> {
    for f in &mut files {
        // On an error every file is dropped, so every temporary is removed.
        f.close()?;
    }
    temp_files::with_lock(|r| {
        for i in 0..files.len() {
            if let Err(e) = r.rename(&files[i].temp, &files[i].target) {
                for f in &mut files[..i] {
                    let _ = std::fs::remove_file(&f.target);
                }
                for f in &mut files[i..] {
                    r.discard(&f.temp);
                    f.settled = true;
                }
                return Err(e);
            }
            files[i].settled = true;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("swabplan-files-atomic-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("dir");
        dir
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .expect("read_dir")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_committed_file_replaces_its_target_and_leaves_no_temporary() {
        let _shared = crate::TEST_REGISTRY.read().unwrap_or_else(std::sync::PoisonError::into_inner);
        let dir = scratch("commit");
        let target = dir.join("out.csv");
        std::fs::write(&target, "old").expect("old");
        let mut f = TempFile::create(&target).expect("create");
        let temp = f.temp_path().to_path_buf();
        let name = temp.file_name().expect("name").to_string_lossy().into_owned();
        assert!(name.starts_with(".out.csv.tmp-"), "{name}");
        assert!(temp_files::with_lock(|r| r.paths().contains(&temp)), "registered while written");
        f.write_all(b"new\n").expect("write");
        assert_eq!(f.flushed_len().expect("len"), 4);
        // The target is untouched until the commit.
        assert_eq!(std::fs::read_to_string(&target).expect("read"), "old");
        f.commit().expect("commit");
        assert_eq!(std::fs::read_to_string(&target).expect("read"), "new\n");
        assert_eq!(names(&dir), ["out.csv"]);
        assert!(temp_files::with_lock(|r| !r.paths().contains(&temp)), "unregistered after the rename");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn an_unsynced_commit_replaces_its_target_whole_and_leaves_no_temporary() {
        let _shared = crate::TEST_REGISTRY.read().unwrap_or_else(std::sync::PoisonError::into_inner);
        let dir = scratch("unsynced");
        let target = dir.join("0001-replan.csv");
        std::fs::write(&target, "old").expect("old");
        // Larger than the write buffer, so that the commit must flush what is buffered.
        let text: String = (0..20_000).map(|i| format!("{i}\n")).collect();
        write_atomic_unsynced(&target, text.as_bytes()).expect("written");
        assert_eq!(std::fs::read_to_string(&target).expect("read"), text);
        assert_eq!(names(&dir), ["0001-replan.csv"]);
        assert!(temp_files::with_lock(|r| r.paths().is_empty() || !r.paths().iter().any(|p| p.starts_with(&dir))));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_dropped_file_is_removed_and_the_target_kept() {
        let _shared = crate::TEST_REGISTRY.read().unwrap_or_else(std::sync::PoisonError::into_inner);
        let dir = scratch("drop");
        let target = dir.join("out.json");
        std::fs::write(&target, "old").expect("old");
        {
            let mut f = TempFile::create(&target).expect("create");
            f.write_all(b"half").expect("write");
        }
        assert_eq!(names(&dir), ["out.json"]);
        assert_eq!(std::fs::read_to_string(&target).expect("read"), "old");
        // A missing directory and a path without a file name are errors, nothing is written.
        assert!(write_atomic(&dir.join("no-such-dir").join("x"), b"x").is_err());
        assert!(TempFile::create(Path::new("/")).is_err());
        assert_eq!(names(&dir), ["out.json"]);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn two_writers_of_one_target_get_distinct_temporaries() {
        let _shared = crate::TEST_REGISTRY.read().unwrap_or_else(std::sync::PoisonError::into_inner);
        let dir = scratch("two");
        let target = dir.join("t");
        let a = TempFile::create(&target).expect("a");
        let b = TempFile::create(&target).expect("b");
        assert_ne!(a.temp_path(), b.temp_path());
        drop((a, b));
        assert!(names(&dir).is_empty());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn commit_all_renames_every_file_or_none() {
        let _shared = crate::TEST_REGISTRY.read().unwrap_or_else(std::sync::PoisonError::into_inner);
        let dir = scratch("all");
        let files: Vec<TempFile> = ["a", "b", "c"]
            .iter()
            .map(|n| {
                let mut f = TempFile::create(dir.join(n)).expect("create");
                f.write_all(n.as_bytes()).expect("write");
                f
            })
            .collect();
        commit_all(files).expect("commit");
        assert_eq!(names(&dir), ["a", "b", "c"]);
        assert_eq!(std::fs::read_to_string(dir.join("b")).expect("b"), "b");

        // The second rename fails (its target is a non-empty directory): the first target is
        // removed again, no temporary is left.
        let dir2 = scratch("all-fail");
        std::fs::create_dir_all(dir2.join("y").join("inside")).expect("blocker");
        let files = vec![TempFile::create(dir2.join("x")).expect("x"), TempFile::create(dir2.join("y")).expect("y")];
        assert!(commit_all(files).is_err());
        assert_eq!(names(&dir2), ["y"]);
        assert!(dir2.join("y").is_dir());
        let _ = std::fs::remove_dir_all(&dir);
        let _ = std::fs::remove_dir_all(&dir2);
    }
}
