//! Atomic output directories: every file of a run is written into a hidden temporary
//! directory beside its final directory, and [`OutputSet::commit`] moves the
//! directories into place only when every file is written. A run that fails (or is
//! dropped before committing) removes its temporaries and leaves the previous
//! outputs untouched; concurrent runs into one directory never mix, since whole
//! directories are swapped under a lock and each run stages its files in a
//! directory of its own.
//!
//! Use: [`OutputSet::new`], [`OutputSet::add_dir`] for each final directory (a
//! directory inside another one is staged inside it), [`OutputSet::write`] (from any
//! thread) or [`OutputSet::create`] for each file, then [`OutputSet::commit`].
//!
//! A final directory that already exists is replaced whole, so it must be one this
//! program wrote: empty, or holding the [`MARKER`] file, `results.json`, or only
//! MatrixMarket exports. Any other directory is refused before anything runs.
//! Files larger than the process's file-size limit (`ulimit -f`) are refused with
//! an error before they are written (writing them would kill the process).

use crate::host::{soft_limit, Limit};
use std::io::Write;
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Name of the marker file in every committed directory.
pub const MARKER: &str = ".rotorfrm-output";

/// How long a commit waits for another run's commit into the same directory.
const LOCK_WAIT: Duration = Duration::from_secs(60);

/// Errors of an output set; every message names the path.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("{path}: {rule}")]
    Refused { path: String, rule: String },
}

fn io_err(p: &Path) -> impl Fn(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: p.display().to_string(),
        source,
    }
}

/// A final directory of an output set (returned by [`OutputSet::add_dir`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OutputDir(usize);

#[derive(Debug)]
struct Staged {
    /// The final directory (absolute, normalized).
    target: PathBuf,
    /// As the user gave it (for messages and the returned paths).
    shown: PathBuf,
    /// Where its files go: its own temporary, or a subdirectory of an enclosing
    /// staged directory's temporary (`parent = Some`).
    temp: PathBuf,
    parent: Option<usize>,
}

/// The files of one run, staged for an atomic commit (see the module docs).
#[derive(Debug)]
pub struct OutputSet {
    dirs: Vec<Staged>,
    written: Mutex<Vec<PathBuf>>,
    committed: bool,
}

impl Default for OutputSet {
    fn default() -> Self {
        Self::new()
    }
}

/// `p` absolute and without `.` / `..` components (lexically; no symlinks resolved).
fn normalize(p: &Path) -> Result<PathBuf, OutputError> {
    let abs = if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir().map_err(io_err(p))?.join(p)
    };
    let mut out = PathBuf::new();
    for c in abs.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other.as_os_str()),
        }
    }
    Ok(out)
}

/// A name unique to this process and call.
fn unique(tag: &str) -> String {
    static SEQ: AtomicU64 = AtomicU64::new(0);
    format!(
        "{tag}-{}-{}",
        std::process::id(),
        SEQ.fetch_add(1, Ordering::Relaxed)
    )
}

fn hidden_sibling(target: &Path, tag: &str) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    target.with_file_name(format!(".{name}.{}", unique(tag)))
}

/// Whether an existing directory may be replaced whole (see the module docs).
fn replaceable(dir: &Path) -> Result<bool, OutputError> {
    let mut entries = vec![];
    for e in std::fs::read_dir(dir).map_err(io_err(dir))? {
        let e = e.map_err(io_err(dir))?;
        entries.push(e.file_name().to_string_lossy().into_owned());
    }
    Ok(entries.is_empty()
        || entries.iter().any(|n| n == MARKER || n == "results.json")
        || entries
            .iter()
            .all(|n| n.ends_with(".mtx") || n.ends_with("_map.json")))
}

/// Whether process `pid` is alive (Linux: `/proc/PID`); unknown counts as alive.
fn alive(pid: u32) -> bool {
    let proc_dir = Path::new("/proc");
    !proc_dir.is_dir() || proc_dir.join(pid.to_string()).exists()
}

/// Removes the temporaries and old copies of `target` left by runs that were killed
/// (their process is gone).
fn remove_stale(target: &Path) {
    let (Some(parent), Some(name)) = (target.parent(), target.file_name()) else {
        return;
    };
    let prefix = format!(".{}.", name.to_string_lossy());
    let Ok(rd) = std::fs::read_dir(parent) else {
        return;
    };
    for e in rd.flatten() {
        let n = e.file_name().to_string_lossy().into_owned();
        let Some(rest) = n.strip_prefix(&prefix) else {
            continue;
        };
        // `tmp-PID-SEQ` or `old-PID-SEQ`
        let mut parts = rest.split('-');
        let (Some(tag), Some(pid)) = (parts.next(), parts.next()) else {
            continue;
        };
        if !matches!(tag, "tmp" | "old") {
            continue;
        }
        if let Ok(pid) = pid.parse::<u32>() {
            if pid != std::process::id() && !alive(pid) {
                let _ = std::fs::remove_dir_all(e.path());
            }
        }
    }
}

/// A commit lock on one final directory (`.NAME.lock` beside it, holding the PID).
struct Lock(PathBuf);

impl Lock {
    fn acquire(target: &Path) -> Result<Lock, OutputError> {
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let path = target.with_file_name(format!(".{name}.lock"));
        let t0 = Instant::now();
        loop {
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut f) => {
                    let _ = write!(f, "{}", std::process::id());
                    return Ok(Lock(path));
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let holder = std::fs::read_to_string(&path)
                        .ok()
                        .and_then(|s| s.trim().parse::<u32>().ok());
                    if holder.is_some_and(|p| !alive(p)) {
                        let _ = std::fs::remove_file(&path);
                        continue;
                    }
                    if t0.elapsed() > LOCK_WAIT {
                        return Err(OutputError::Refused {
                            path: target.display().to_string(),
                            rule: format!(
                                "another run is writing this directory (lock file {} held for over {} s); wait for it or remove the lock file",
                                path.display(),
                                LOCK_WAIT.as_secs()
                            ),
                        });
                    }
                    std::thread::sleep(Duration::from_millis(20));
                }
                Err(e) => return Err(io_err(&path)(e)),
            }
        }
    }
}

impl Drop for Lock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

impl OutputSet {
    pub fn new() -> Self {
        Self {
            dirs: vec![],
            written: Mutex::new(vec![]),
            committed: false,
        }
    }

    /// Registers the final directory `dir` (created on commit, replaced whole if it
    /// exists). Refused: an empty path, `/`, an existing file, and an existing
    /// directory this program did not write. A directory inside one already
    /// registered is staged inside it; one enclosing a registered one is refused.
    pub fn add_dir(&mut self, dir: &Path) -> Result<OutputDir, OutputError> {
        let refused = |rule: &str| OutputError::Refused {
            path: dir.display().to_string(),
            rule: rule.into(),
        };
        if dir.as_os_str().is_empty() {
            return Err(refused(
                "an output directory must be named (got an empty path)",
            ));
        }
        let target = normalize(dir)?;
        if target.file_name().is_none() || target.parent().is_none() {
            return Err(refused("the root directory cannot be an output directory"));
        }
        if let Ok(cwd) = std::env::current_dir().and_then(|c| c.canonicalize()) {
            if target.canonicalize().is_ok_and(|t| cwd.starts_with(t)) {
                return Err(refused(
                    "the output directory contains the current directory; it is replaced whole by every run, so name a directory of its own",
                ));
            }
        }
        for (k, d) in self.dirs.iter().enumerate() {
            if d.target == target {
                return Ok(OutputDir(k));
            }
            if d.target.starts_with(&target) {
                return Err(refused(&format!(
                    "contains the output directory {}; give directories that do not enclose each other, or one inside the other",
                    d.shown.display()
                )));
            }
        }
        let enclosing = self
            .dirs
            .iter()
            .enumerate()
            .filter(|(_, d)| d.parent.is_none() && target.starts_with(&d.target))
            .map(|(k, _)| k)
            .next();
        let (temp, parent) = match enclosing {
            Some(k) => {
                let rel = target
                    .strip_prefix(&self.dirs[k].target)
                    .expect("checked by starts_with");
                (self.dirs[k].temp.join(rel), Some(k))
            }
            None => {
                match std::fs::metadata(&target) {
                    Ok(m) if !m.is_dir() => {
                        return Err(refused("exists and is not a directory"));
                    }
                    Ok(_) => {
                        if !replaceable(&target)? {
                            return Err(refused(&format!(
                                "exists and was not written by this program (no {MARKER}, results.json or MatrixMarket files); every run replaces its output directory whole, so give a new or empty directory"
                            )));
                        }
                    }
                    Err(_) => {}
                }
                let parent_dir = target.parent().expect("checked above");
                std::fs::create_dir_all(parent_dir).map_err(io_err(parent_dir))?;
                remove_stale(&target);
                let temp = hidden_sibling(&target, "tmp");
                std::fs::create_dir(&temp).map_err(io_err(&temp))?;
                (temp, None)
            }
        };
        std::fs::create_dir_all(&temp).map_err(io_err(&temp))?;
        self.dirs.push(Staged {
            target,
            shown: dir.to_path_buf(),
            temp,
            parent,
        });
        Ok(OutputDir(self.dirs.len() - 1))
    }

    fn staged_path(&self, dir: OutputDir, rel: &str) -> Result<(PathBuf, PathBuf), OutputError> {
        let d = &self.dirs[dir.0];
        let relp = Path::new(rel);
        if relp.is_absolute()
            || relp
                .components()
                .any(|c| !matches!(c, Component::Normal(_)))
        {
            return Err(OutputError::Refused {
                path: rel.into(),
                rule: "output file names are relative paths without `..`".into(),
            });
        }
        let staged = d.temp.join(relp);
        if let Some(p) = staged.parent() {
            std::fs::create_dir_all(p).map_err(io_err(p))?;
        }
        Ok((staged, d.shown.join(relp)))
    }

    /// Refuses a file of `len` bytes above the file-size limit (`ulimit -f`).
    fn check_size(shown: &Path, len: u64) -> Result<(), OutputError> {
        match soft_limit(Limit::FileSize) {
            Some(cap) if len > cap => Err(OutputError::Refused {
                path: shown.display().to_string(),
                rule: format!(
                    "{len} bytes exceed the process's file-size limit of {cap} bytes (ulimit -f)"
                ),
            }),
            _ => Ok(()),
        }
    }

    /// Writes the file `rel` (relative path) of directory `dir`. Thread-safe.
    pub fn write(
        &self,
        dir: OutputDir,
        rel: &str,
        bytes: impl AsRef<[u8]>,
    ) -> Result<(), OutputError> {
        let bytes = bytes.as_ref();
        let (staged, shown) = self.staged_path(dir, rel)?;
        Self::check_size(&shown, bytes.len() as u64)?;
        std::fs::write(&staged, bytes).map_err(io_err(&shown))?;
        self.record(shown);
        Ok(())
    }

    /// Opens the file `rel` of directory `dir` for streaming. The file-size limit
    /// is checked by [`OutputFile`] before every write.
    pub fn create(&self, dir: OutputDir, rel: &str) -> Result<OutputFile, OutputError> {
        let (staged, shown) = self.staged_path(dir, rel)?;
        let f = std::fs::File::create(&staged).map_err(io_err(&shown))?;
        self.record(shown.clone());
        Ok(OutputFile {
            inner: std::io::BufWriter::new(f),
            shown,
            len: 0,
            cap: soft_limit(Limit::FileSize),
        })
    }

    fn record(&self, shown: PathBuf) {
        self.written
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(shown);
    }

    /// The final paths of the files written so far (in the order written).
    pub fn files(&self) -> Vec<PathBuf> {
        self.written
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }

    /// The final directory of `dir` as it was given.
    pub fn path(&self, dir: OutputDir) -> &Path {
        &self.dirs[dir.0].shown
    }

    /// Moves every staged directory into place (under a lock per directory, in a
    /// fixed order) and returns the final paths of the written files.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, OutputError> {
        let mut roots: Vec<usize> = (0..self.dirs.len())
            .filter(|&k| self.dirs[k].parent.is_none())
            .collect();
        roots.sort_by(|&a, &b| self.dirs[a].target.cmp(&self.dirs[b].target));
        for &k in &roots {
            let d = &self.dirs[k];
            std::fs::write(
                d.temp.join(MARKER),
                "Written by rotorfrm. The next run into this directory replaces it whole.\n",
            )
            .map_err(io_err(&d.temp))?;
        }
        let mut locks = vec![];
        for &k in &roots {
            locks.push(Lock::acquire(&self.dirs[k].target)?);
        }
        for &k in &roots {
            let d = &self.dirs[k];
            let old = match std::fs::metadata(&d.target) {
                Ok(m) => {
                    if !m.is_dir() || !replaceable(&d.target)? {
                        return Err(OutputError::Refused {
                            path: d.shown.display().to_string(),
                            rule: "was replaced by something this program did not write while the run was going on; nothing was moved".into(),
                        });
                    }
                    let old = hidden_sibling(&d.target, "old");
                    std::fs::rename(&d.target, &old).map_err(io_err(&d.shown))?;
                    Some(old)
                }
                Err(_) => None,
            };
            if let Err(e) = std::fs::rename(&d.temp, &d.target) {
                if let Some(o) = &old {
                    let _ = std::fs::rename(o, &d.target);
                }
                return Err(io_err(&d.shown)(e));
            }
            if let Some(o) = old {
                let _ = std::fs::remove_dir_all(o);
            }
        }
        drop(locks);
        self.committed = true;
        Ok(self.files())
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        if self.committed {
            return;
        }
        for d in &self.dirs {
            if d.parent.is_none() {
                let _ = std::fs::remove_dir_all(&d.temp);
            }
        }
    }
}

/// A file of an output set open for streaming (buffered); [`OutputFile::finish`]
/// flushes it.
pub struct OutputFile {
    inner: std::io::BufWriter<std::fs::File>,
    shown: PathBuf,
    len: u64,
    cap: Option<u64>,
}

impl OutputFile {
    /// Flushes the file; errors name it.
    pub fn finish(mut self) -> Result<(), OutputError> {
        self.inner.flush().map_err(io_err(&self.shown))
    }
}

impl Write for OutputFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if let Some(cap) = self.cap {
            if self.len + buf.len() as u64 > cap {
                return Err(std::io::Error::other(format!(
                    "{}: more than {cap} bytes, the process's file-size limit (ulimit -f)",
                    self.shown.display()
                )));
            }
        }
        let n = self.inner.write(buf)?;
        self.len += n as u64;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("rotorfrm-outset-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn hidden(parent: &Path) -> Vec<String> {
        std::fs::read_dir(parent)
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with('.'))
            .collect()
    }

    #[test]
    fn files_appear_only_on_commit_and_replace_the_previous_set_whole() {
        let root = scratch("commit");
        let out = root.join("out");
        let mut s = OutputSet::new();
        let d = s.add_dir(&out).unwrap();
        let m = s.add_dir(&out.join("matrices")).unwrap();
        s.write(d, "results.json", "{}\n").unwrap();
        s.write(d, "figures/a.svg", "<svg/>").unwrap();
        s.write(m, "row0_A.mtx", "x").unwrap();
        assert!(!out.exists(), "nothing is visible before the commit");
        let files = s.commit().unwrap();
        assert_eq!(files.len(), 3);
        assert!(out.join("figures/a.svg").is_file() && out.join("matrices/row0_A.mtx").is_file());
        assert!(out.join(MARKER).is_file());
        // a second set without figures replaces the first whole
        let mut s = OutputSet::new();
        let d = s.add_dir(&out).unwrap();
        s.write(d, "results.json", "[]\n").unwrap();
        s.commit().unwrap();
        assert_eq!(
            std::fs::read_to_string(out.join("results.json")).unwrap(),
            "[]\n"
        );
        assert!(!out.join("figures").exists() && !out.join("matrices").exists());
        assert!(
            hidden(&root).is_empty(),
            "no temporaries left: {:?}",
            hidden(&root)
        );
    }

    #[test]
    fn a_dropped_set_leaves_the_previous_outputs_untouched() {
        let root = scratch("drop");
        let out = root.join("out");
        let mut s = OutputSet::new();
        let d = s.add_dir(&out).unwrap();
        s.write(d, "results.json", "old").unwrap();
        s.commit().unwrap();
        {
            let mut s = OutputSet::new();
            let d = s.add_dir(&out).unwrap();
            s.write(d, "results.json", "new").unwrap();
            // dropped without commit: a failed run
        }
        assert_eq!(
            std::fs::read_to_string(out.join("results.json")).unwrap(),
            "old"
        );
        assert!(hidden(&root).is_empty(), "{:?}", hidden(&root));
    }

    #[test]
    fn foreign_directories_files_and_empty_paths_are_refused() {
        let root = scratch("refuse");
        let mine = root.join("mine");
        std::fs::create_dir_all(&mine).unwrap();
        std::fs::write(mine.join("thesis.tex"), "precious").unwrap();
        let mut s = OutputSet::new();
        let e = s.add_dir(&mine).unwrap_err().to_string();
        assert!(e.contains("not written by this program"), "{e}");
        std::fs::write(root.join("file"), "x").unwrap();
        assert!(s.add_dir(&root.join("file")).is_err());
        assert!(s
            .add_dir(Path::new(""))
            .unwrap_err()
            .to_string()
            .contains("empty path"));
        assert!(s.add_dir(Path::new("/")).is_err());
        assert!(s.add_dir(Path::new(".")).is_err(), "the current directory");
        // an empty existing directory is fine
        std::fs::create_dir_all(root.join("empty")).unwrap();
        assert!(s.add_dir(&root.join("empty")).is_ok());
        assert!(s.add_dir(&root).is_err(), "encloses a registered directory");
        assert_eq!(
            std::fs::read_to_string(mine.join("thesis.tex")).unwrap(),
            "precious"
        );
    }

    #[test]
    fn concurrent_sets_into_one_directory_never_mix() {
        let root = scratch("concurrent");
        let out = root.join("out");
        std::thread::scope(|sc| {
            for t in 0..4 {
                let out = out.clone();
                sc.spawn(move || {
                    for k in 0..10 {
                        let mut s = OutputSet::new();
                        let d = s.add_dir(&out).unwrap();
                        let tag = format!("{t}-{k}");
                        for f in ["results.json", "report.md", "index.html"] {
                            s.write(d, f, &tag).unwrap();
                        }
                        s.commit().unwrap();
                    }
                });
            }
        });
        let tags: Vec<String> = ["results.json", "report.md", "index.html"]
            .iter()
            .map(|f| std::fs::read_to_string(out.join(f)).unwrap())
            .collect();
        assert!(tags.iter().all(|t| t == &tags[0]), "mixed: {tags:?}");
        assert!(hidden(&root).is_empty(), "{:?}", hidden(&root));
    }

    #[test]
    fn relative_names_cannot_escape_their_directory() {
        let root = scratch("escape");
        let mut s = OutputSet::new();
        let d = s.add_dir(&root.join("out")).unwrap();
        assert!(s.write(d, "../x", "x").is_err());
        assert!(s.write(d, "/etc/x", "x").is_err());
    }
}
