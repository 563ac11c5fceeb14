//! The process-wide registry of temporary output files, so that a program stopping early (a
//! time limit, an interrupt) can remove every half-written file it created and leave nothing
//! behind.
//!
//! Protocol for a writer that writes `.NAME.tmp-...` and renames it over its target (every
//! writer of the workspace follows it through [`crate::atomic`]):
//! 1. create the temporary file through [`create`] (registered and created under the lock);
//! 2. write it (without the lock);
//! 3. rename it through [`rename`] (renamed and unregistered under the lock), or on failure
//!    [`discard`] it. Several renames that must happen all or none go inside one [`with_lock`].
//!
//! The stopper (the program's watchdog) takes the lock, calls [`Registry::remove_all`] and ends
//! the process without ever releasing it. Since creation and rename happen under the lock, no
//! registered file is created or renamed after the sweep, and a set of renames done under one
//! lock is seen whole or not at all. A path registered before it exists (a target name another
//! writer will create) is removed by the sweep too; files are removed newest first, so a file
//! renamed onto an older registered path during the sweep is still caught.
//!
//! The registry lives in this crate, below every other of the workspace, so that every writer
//! (the roadmap file in `planner`, the schedule and MCAP writers in `tasks`, the program's
//! workspace files and `run` command) reaches the same one. It only holds paths; it never
//! removes anything by itself.

use std::fs::{File, OpenOptions};
use std::io;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// Registered paths, oldest first.
static REGISTRY: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// The registry, locked (see [`with_lock`]).
pub struct Registry<'a>(MutexGuard<'a, Vec<PathBuf>>);

impl Registry<'_> {
    /// Records `path` as a temporary file to remove if the program stops early (once only).
    pub fn register(&mut self, path: &Path) {
        if !self.0.iter().any(|p| p == path) {
            self.0.push(path.to_path_buf());
        }
    }

    /// Forgets `path` (it was renamed or removed).
    pub fn unregister(&mut self, path: &Path) {
        self.0.retain(|p| p != path);
    }

    /// The registered paths, oldest first.
    pub fn paths(&self) -> &[PathBuf] {
        &self.0
    }

    /// Registers `path` and opens it with `options`; unregistered again when that fails.
    pub fn create(&mut self, path: &Path, options: &OpenOptions) -> io::Result<File> {
        self.register(path);
        options.open(path).inspect_err(|_| self.unregister(path))
    }

    /// Renames `from` over `to`; `from` is unregistered when the rename succeeds.
    pub fn rename(&mut self, from: &Path, to: &Path) -> io::Result<()> {
        std::fs::rename(from, to)?;
        self.unregister(from);
        Ok(())
    }

    /// Removes `path` (when it exists) and unregisters it.
    pub fn discard(&mut self, path: &Path) {
        let _ = std::fs::remove_file(path);
        self.unregister(path);
    }

    /// Removes every registered file that exists, newest first, and empties the registry;
    /// returns how many files were removed.
    pub fn remove_all(&mut self) -> usize {
        let removed = self.0.iter().rev().filter(|p| std::fs::remove_file(p).is_ok()).count();
        self.0.clear();
        removed
    }
}

/// Runs `f` with the registry locked. Not reentrant: `f` must use the [`Registry`] it is given,
/// not the free functions of this module.
pub fn with_lock<R>(f: impl FnOnce(&mut Registry<'_>) -> R) -> R {
    // A writer that panicked while holding the lock left the list itself consistent.
    let guard = REGISTRY.lock().unwrap_or_else(PoisonError::into_inner);
    f(&mut Registry(guard))
}

/// [`Registry::register`] under the lock.
pub fn register(path: &Path) {
    with_lock(|r| r.register(path));
}

/// [`Registry::unregister`] under the lock.
pub fn unregister(path: &Path) {
    with_lock(|r| r.unregister(path));
}

/// [`Registry::create`] under the lock.
pub fn create(path: &Path, options: &OpenOptions) -> io::Result<File> {
    with_lock(|r| r.create(path, options))
}

/// [`Registry::rename`] under the lock.
pub fn rename(from: &Path, to: &Path) -> io::Result<()> {
    with_lock(|r| r.rename(from, to))
}

/// [`Registry::discard`] under the lock.
pub fn discard(path: &Path) {
    with_lock(|r| r.discard(path));
}

/// [`Registry::remove_all`] under the lock.
pub fn remove_all() -> usize {
    with_lock(|r| r.remove_all())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn create_rename_and_remove_all_keep_the_registry_in_step_with_the_files() {
        // `remove_all` sweeps the other tests' temporaries too: run alone.
        let _alone = crate::TEST_REGISTRY.write().unwrap_or_else(PoisonError::into_inner);
        let dir = std::env::temp_dir().join(format!("swabplan-temp-files-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("dir");
        let (a, b, target) = (dir.join(".a.tmp"), dir.join(".b.tmp"), dir.join("a"));
        let mut options = OpenOptions::new();
        options.write(true).create_new(true);
        drop(create(&a, &options).expect("a"));
        drop(create(&b, &options).expect("b"));
        // Creating an existing file with create_new fails and leaves it unregistered.
        assert!(create(&b, &options).is_err());
        assert!(with_lock(|r| !r.paths().contains(&b)));
        register(&b);
        rename(&a, &target).expect("rename");
        assert!(with_lock(|r| !r.paths().contains(&a) && r.paths().contains(&b)));
        register(&dir.join("never-created"));
        // `b` at least (the other tests of this crate wait for this one).
        assert!(remove_all() >= 1);
        assert!(!b.exists() && target.exists());
        assert!(with_lock(|r| r.paths().is_empty()));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
