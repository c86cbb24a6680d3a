//! An atomic output directory.
//!
//! [`OutputDir::create`] makes a hidden temporary sibling of the requested directory
//! (`.NAME.tmp-PID-TOKEN` in the same parent, so the final rename never crosses file systems;
//! TOKEN is a random per-run token). All files are written there. Only [`OutputDir::commit`],
//! called once the whole analysis has succeeded, moves it into place; dropping an uncommitted
//! `OutputDir` (an error anywhere, `?`) deletes it. An error therefore leaves no partial output
//! behind, and a previous result in the target directory survives a failed run untouched.
//!
//! An existing target directory is replaced only if it is empty or holds exactly what squeal
//! wrote there: the marker file [`MARKER_FILE`] is a manifest listing every file of the run with
//! its size and content hash, and the directory must contain those files, unchanged, and nothing
//! else. A file squeal did not write (a user's notes, a copied marker next to a thesis) or one
//! changed since makes the run refuse with an error naming it, so `--out .` or `--out $HOME` can
//! never delete a user's files. A target whose files this process may not delete (a
//! write-protected directory) is refused before anything is moved, and so is a symbolic link.
//!
//! # One run per target
//! A run holds an advisory lock (`flock`) on `.NAME.squeal-lock` beside the target from
//! [`OutputDir::create`] until it commits or fails; a second run into the same `--out` refuses
//! at once, saying that another squeal run (by its process id) is writing it. The lock file is
//! removed when the run ends.
//!
//! # Interrupted runs
//! The temporary directories of the running process are registered; SIGINT, SIGTERM and SIGHUP
//! ([`install_signal_cleanup`]) remove them, the lock and the parents they created before
//! exiting (and put a previous output back if the signal came between the two renames of a
//! commit). A run killed without a chance to clean up (SIGKILL, power loss) leaves its
//! `.NAME.tmp-PID-TOKEN`; the next run writing the same target removes it once its process no
//! longer exists, and only if its marker carries the run token of its name and every file in it
//! is one that run wrote (listed in the marker). A previous output a killed run had moved aside
//! (`.NAME.old-PID-TOKEN`, a complete output whose files match its manifest) is put back when
//! the target is missing, and removed when the target holds the newer results.

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use serde::Serialize;

use crate::csv::CsvTable;
use crate::error::CliError;
use crate::stamp::{json_text, software_id, Stamp};

/// Name of the marker file that identifies a directory written by squeal: the manifest of the
/// files it wrote there.
pub const MARKER_FILE: &str = ".squeal-output";

/// First line of a manifest.
const MANIFEST_HEAD: &str = "squeal output directory";

/// First words of the marker of a directory being written: `WRITING_HEAD run TOKEN`, then one
/// `name FILE` line per file of the run.
const WRITING_HEAD: &str = "squeal output directory (being written)";

/// Hexadecimal digits of a run token.
const TOKEN_DIGITS: usize = 16;

/// Exit code after an interrupting signal (128 + SIGINT, the shell's convention for Ctrl-C).
pub const EXIT_INTERRUPTED: i32 = 130;

/// What a signal handler undoes for one run of this process not yet committed or dropped.
struct Live {
    target: PathBuf,
    tmp: PathBuf,
    /// Parent directories `create` made (innermost first).
    made_parents: Vec<PathBuf>,
    lock: Option<PathBuf>,
    /// The previous output while a commit has it moved aside.
    old: Option<PathBuf>,
}

static LIVE: Mutex<Vec<Live>> = Mutex::new(Vec::new());

fn lock_live() -> std::sync::MutexGuard<'static, Vec<Live>> {
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// Remove a temporary directory and then the parents created for it (innermost first; only
/// empty ones: `remove_dir` refuses others).
fn remove_temporary(tmp: &Path, made_parents: &[PathBuf]) {
    let _ = fs::remove_dir_all(tmp);
    for d in made_parents {
        if fs::remove_dir(d).is_err() {
            break;
        }
    }
}

/// Install the handler of SIGINT, SIGTERM and SIGHUP: remove this process's temporary output
/// directories, their locks and the parents created for them, say so on stderr and exit with
/// [`EXIT_INTERRUPTED`]. Call once, at the start of `main`.
pub fn install_signal_cleanup() {
    let _ = ctrlc::set_handler(|| {
        let live = lock_live();
        for l in live.iter() {
            if let Some(old) = &l.old {
                if fs::symlink_metadata(&l.target).is_err() {
                    let _ = fs::rename(old, &l.target);
                }
            }
            if let Some(lock) = &l.lock {
                let _ = fs::remove_file(lock);
            }
            remove_temporary(&l.tmp, &l.made_parents);
        }
        eprintln!("error: interrupted; partial results removed");
        std::process::exit(EXIT_INTERRUPTED);
    });
}

/// 64-bit FNV-1a over the bytes of a file, 8 bytes at a time (a change detector, not a
/// cryptographic hash), and its length.
fn content_hash(path: &Path) -> io::Result<(u64, u64)> {
    use std::io::Read;
    let mut f = fs::File::open(path)?;
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut len: u64 = 0;
    let mut buf = vec![0u8; 1 << 16];
    loop {
        let n = f.read(&mut buf)?;
        if n == 0 {
            break;
        }
        len += n as u64;
        let mut chunks = buf[..n].chunks_exact(8);
        for c in &mut chunks {
            h ^= u64::from_le_bytes(c.try_into().expect("8 bytes"));
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        for &b in chunks.remainder() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    Ok((len, h))
}

/// The files a manifest lists: `(name, size, hash)`; `None` if `text` is not a manifest.
fn parse_manifest(text: &str) -> Option<Vec<(String, u64, u64)>> {
    let mut lines = text.lines();
    let head = lines.next()?;
    if !head.starts_with(MANIFEST_HEAD) || head.starts_with(WRITING_HEAD) {
        return None;
    }
    let mut out = Vec::new();
    for l in lines {
        let l = l.trim();
        if l.is_empty() {
            continue;
        }
        // `file SIZE HASH NAME` — the name last, so it may contain spaces
        let mut it = l.splitn(4, ' ');
        if it.next()? != "file" {
            return None;
        }
        let size = it.next()?.parse().ok()?;
        let hash = u64::from_str_radix(it.next()?, 16).ok()?;
        out.push((it.next()?.to_string(), size, hash));
    }
    Some(out)
}

/// The run token a marker's first line names (`… run TOKEN` / `… run TOKEN: …`).
fn marker_token(head: &str) -> Option<&str> {
    let (_, tail) = head.split_once(" run ")?;
    let token = tail.get(..TOKEN_DIGITS)?;
    let rest = &tail[TOKEN_DIGITS..];
    (is_token(token) && (rest.is_empty() || rest.starts_with(':'))).then_some(token)
}

fn is_token(t: &str) -> bool {
    t.len() == TOKEN_DIGITS && t.bytes().all(|b| matches!(b, b'0'..=b'9' | b'a'..=b'f'))
}

/// A fresh run token: 16 hexadecimal digits from the process's randomly keyed hasher, its id,
/// a sequence number and the time.
fn run_token() -> String {
    use std::hash::{BuildHasher, Hasher};
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u32(std::process::id());
    h.write_u64(SEQ.fetch_add(1, Ordering::Relaxed));
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    h.write_u128(now);
    format!("{:016x}", h.finish())
}

/// Whether process `pid` still exists (Linux: `/proc/PID`); `true` where that cannot be told,
/// so nothing of a live run is ever swept.
fn process_alive(pid: u32) -> bool {
    let proc_dir = Path::new("/proc");
    if !proc_dir.join("self").exists() {
        return true;
    }
    proc_dir.join(pid.to_string()).exists()
}

/// A temporary (`.NAME.tmp-PID-TOKEN`) or set-aside (`.NAME.old-PID-TOKEN`) directory of a run
/// writing target `NAME`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Leftover<'a> {
    Temporary { pid: u32, token: &'a str },
    MovedAside { pid: u32 },
}

/// What `entry` (a name in the target's parent) is for target `name`, if anything.
fn leftover<'a>(name: &str, entry: &'a str) -> Option<Leftover<'a>> {
    let rest = entry.strip_prefix('.')?.strip_prefix(name)?;
    let (temporary, tail) = if let Some(t) = rest.strip_prefix(".tmp-") {
        (true, t)
    } else {
        (false, rest.strip_prefix(".old-")?)
    };
    let (pid, token) = tail.split_once('-')?;
    if pid.is_empty() || !pid.bytes().all(|b| b.is_ascii_digit()) || !is_token(token) {
        return None;
    }
    let pid = pid.parse().ok()?;
    Some(if temporary {
        Leftover::Temporary { pid, token }
    } else {
        Leftover::MovedAside { pid }
    })
}

/// The text of a marker, read with a size bound (a manifest is a few hundred bytes).
fn read_marker(marker: &Path) -> io::Result<String> {
    use std::io::Read;
    const LIMIT: u64 = 1 << 20;
    let meta = fs::symlink_metadata(marker)?;
    if !meta.is_file() || meta.len() > LIMIT {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            format!("not a regular file of at most {LIMIT} bytes"),
        ));
    }
    let mut text = String::new();
    fs::File::open(marker)?
        .take(LIMIT)
        .read_to_string(&mut text)?;
    Ok(text)
}

/// Whether `dir` holds only what one squeal run wrote: its marker names the run `token` (when
/// given) and every other entry is a regular file the marker lists — by name for a directory
/// being written, by name, size and hash for a finished one.
fn holds_only_run_files(dir: &Path, token: Option<&str>) -> bool {
    let Ok(text) = read_marker(&dir.join(MARKER_FILE)) else {
        return false;
    };
    let head = text.lines().next().unwrap_or("");
    if token.is_some_and(|t| marker_token(head) != Some(t)) {
        return false;
    }
    let writing = head.starts_with(WRITING_HEAD);
    let names: Vec<&str> = text
        .lines()
        .filter_map(|l| l.strip_prefix("name "))
        .collect();
    let manifest = if writing {
        None
    } else {
        match parse_manifest(&text) {
            Some(m) => Some(m),
            None => return false,
        }
    };
    let Ok(entries) = fs::read_dir(dir) else {
        return false;
    };
    for e in entries {
        let Ok(e) = e else { return false };
        let n = e.file_name().to_string_lossy().into_owned();
        if n == MARKER_FILE {
            continue;
        }
        let path = e.path();
        if !fs::symlink_metadata(&path).is_ok_and(|m| m.is_file()) {
            return false;
        }
        let ours = match &manifest {
            None => names.contains(&n.as_str()),
            Some(m) => m.iter().any(|(l, size, hash)| {
                *l == n && content_hash(&path).is_ok_and(|got| got == (*size, *hash))
            }),
        };
        if !ours {
            return false;
        }
    }
    true
}

/// What [`sweep_stale`] did with one leftover.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Swept {
    Removed(PathBuf),
    Restored(PathBuf),
}

/// Clean up, in `parent`, what runs writing target `name` left behind when they were killed
/// (their processes no longer exist): their temporary directories, and previous outputs moved
/// aside during a commit — put back if the target is missing, removed if it holds the newer
/// results. Only directories [`holds_only_run_files`] accepts are touched.
fn sweep_stale(parent: &Path, name: &str) -> Vec<Swept> {
    let mut done = Vec::new();
    let Ok(entries) = fs::read_dir(parent) else {
        return done;
    };
    let target = parent.join(name);
    for e in entries.flatten() {
        let entry = e.file_name().to_string_lossy().into_owned();
        let Some(kind) = leftover(name, &entry) else {
            continue;
        };
        let pid = match kind {
            Leftover::Temporary { pid, .. } | Leftover::MovedAside { pid } => pid,
        };
        if pid == std::process::id() || process_alive(pid) {
            continue;
        }
        let path = e.path();
        if !fs::symlink_metadata(&path).is_ok_and(|m| m.is_dir()) {
            continue;
        }
        match kind {
            Leftover::Temporary { token, .. } => {
                if holds_only_run_files(&path, Some(token)) && fs::remove_dir_all(&path).is_ok() {
                    done.push(Swept::Removed(path));
                }
            }
            Leftover::MovedAside { .. } => {
                if !holds_only_run_files(&path, None) {
                    continue;
                }
                if fs::symlink_metadata(&target).is_err() {
                    if fs::rename(&path, &target).is_ok() {
                        done.push(Swept::Restored(path));
                    }
                } else if fs::remove_dir_all(&path).is_ok() {
                    done.push(Swept::Removed(path));
                }
            }
        }
    }
    done
}

static SEQ: AtomicU64 = AtomicU64::new(0);

/// How often [`TargetLock::acquire`] makes the parent again when another run's cleanup removed
/// it (each time needs another run to create and remove it in between, so a few suffice).
const PARENT_RETRIES: u32 = 8;

/// The advisory lock of one target (module docs, "One run per target").
#[derive(Debug)]
struct TargetLock {
    path: PathBuf,
    /// Held open for the lock: closing it unlocks.
    _file: fs::File,
}

impl TargetLock {
    /// Take the lock of `target` (`.NAME.squeal-lock` in `parent`), or refuse naming the
    /// process that holds it.
    fn acquire(target: &Path, parent: &Path, name: &str) -> Result<TargetLock, CliError> {
        let path = parent.join(format!(".{name}.squeal-lock"));
        let mut vanished = 0;
        loop {
            let open = fs::OpenOptions::new()
                .read(true)
                .write(true)
                .create(true)
                .truncate(false)
                .open(&path);
            let mut file = match open {
                // Another run that failed removes the parent it created once it is empty,
                // which it can be between `create_dir_all` and this open: make it again.
                // Once the lock file is in it, no run's cleanup removes it.
                Err(e) if e.kind() == io::ErrorKind::NotFound && vanished < PARENT_RETRIES => {
                    vanished += 1;
                    fs::create_dir_all(parent)
                        .map_err(|e| CliError::io("cannot create directory", parent, &e))?;
                    continue;
                }
                open => open.map_err(|e| cannot_create(target, parent, &e))?,
            };
            if !try_lock(&file).map_err(|e| CliError::io("cannot lock", &path, &e))? {
                let holder = fs::read_to_string(&path).unwrap_or_default();
                let holder = holder.trim();
                let who = if holder.is_empty() || !holder.bytes().all(|b| b.is_ascii_digit()) {
                    String::new()
                } else {
                    format!(" (process {holder})")
                };
                return Err(CliError::output(format!(
                    "--out `{}`: another squeal run{who} is writing it; wait for it to finish or choose another --out",
                    target.display()
                )));
            }
            // A run that finishes removes the lock file before it unlocks: the file locked
            // here must still be the one at `path`, else lock the new one.
            if same_file(&file, &path) {
                file.set_len(0)
                    .and_then(|_| write!(file, "{}", std::process::id()))
                    .map_err(|e| CliError::io("cannot write", &path, &e))?;
                return Ok(TargetLock { path, _file: file });
            }
        }
    }
}

impl Drop for TargetLock {
    fn drop(&mut self) {
        // removed while still locked (see `acquire`); closing the file unlocks it
        let _ = fs::remove_file(&self.path);
    }
}

/// `flock(LOCK_EX | LOCK_NB)`: `Ok(false)` when another process holds the lock.
#[cfg(unix)]
fn try_lock(file: &fs::File) -> io::Result<bool> {
    use std::os::unix::io::AsRawFd;
    // SAFETY: flock on a file descriptor this `File` owns for the duration of the call.
    let r = unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
    if r == 0 {
        return Ok(true);
    }
    let e = io::Error::last_os_error();
    if e.kind() == io::ErrorKind::WouldBlock {
        Ok(false)
    } else {
        Err(e)
    }
}

/// Without `flock` (not Unix) runs are not locked.
#[cfg(not(unix))]
fn try_lock(_: &fs::File) -> io::Result<bool> {
    Ok(true)
}

/// Whether the open `file` is the file at `path` (same device and inode).
#[cfg(unix)]
fn same_file(file: &fs::File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), fs::symlink_metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_: &fs::File, path: &Path) -> bool {
    path.exists()
}

/// An output directory being filled; see the module docs for the atomicity rules.
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    tmp: PathBuf,
    /// Parent directories that `create` made (innermost first), removed again if the run fails.
    made_parents: Vec<PathBuf>,
    files: Vec<String>,
    committed: bool,
    /// This run's token (in the temporary directory's name and its marker).
    token: String,
    lock: Option<TargetLock>,
}

/// `--out TARGET` cannot be written because its directory `parent` does not take new entries.
fn cannot_create(target: &Path, parent: &Path, e: &std::io::Error) -> CliError {
    CliError::output(format!(
        "--out `{}`: cannot create the output directory in `{}`: {e}",
        target.display(),
        parent.display()
    ))
}

impl OutputDir {
    /// Start writing results destined for `target`. Checks up front that `target` may be
    /// (re)placed, takes its lock, and creates the temporary sibling directory (creating
    /// missing parents).
    pub fn create(target: &Path) -> Result<OutputDir, CliError> {
        let name = target
            .file_name()
            .and_then(|n| n.to_str())
            .filter(|n| *n != "." && *n != "..")
            .ok_or_else(|| {
                CliError::usage(format!(
                    "--out `{}`: expected a directory path ending in a name",
                    target.display()
                ))
            })?
            .to_string();
        check_replaceable(target)?;
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let made_parents: Vec<PathBuf> = parent
            .ancestors()
            .take_while(|a| !a.as_os_str().is_empty() && !a.exists())
            .map(Path::to_path_buf)
            .collect();
        fs::create_dir_all(&parent)
            .map_err(|e| CliError::io("cannot create directory", &parent, &e))?;
        let token = run_token();
        let tmp = parent.join(format!(".{name}.tmp-{}-{token}", std::process::id()));
        let mut dir = OutputDir {
            target: target.to_path_buf(),
            tmp: tmp.clone(),
            made_parents,
            files: Vec::new(),
            committed: false,
            token,
            lock: None,
        };
        let lock = TargetLock::acquire(target, &parent, &name)?;
        {
            // registered before the temporary directory exists, so a signal never misses it
            let mut live = lock_live();
            live.push(Live {
                target: dir.target.clone(),
                tmp: dir.tmp.clone(),
                made_parents: dir.made_parents.clone(),
                lock: Some(lock.path.clone()),
                old: None,
            });
        }
        dir.lock = Some(lock);
        for done in sweep_stale(&parent, &name) {
            match done {
                Swept::Removed(p) => eprintln!(
                    "note: removed `{}`, left behind by an interrupted squeal run",
                    p.display()
                ),
                Swept::Restored(p) => eprintln!(
                    "note: restored `{}` from `{}`, where an interrupted squeal run had moved it aside",
                    target.display(),
                    p.display()
                ),
            }
        }
        // the target as it is now (a restored previous output is checked again)
        check_replaceable(target)?;
        // named by the user's path: the temporary one means nothing to them
        fs::create_dir(&tmp).map_err(|e| cannot_create(target, &parent, &e))?;
        let marker = dir.tmp.join(MARKER_FILE);
        fs::write(&marker, format!("{WRITING_HEAD} run {}\n", dir.token))
            .map_err(|e| cannot_create(target, &parent, &e))?;
        Ok(dir)
    }

    /// The final directory the results will appear in.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Where a file called `name` is written now (inside the temporary directory), for writers
    /// that need a path (plots). Records `name` in [`OutputDir::files`] and in the marker.
    pub fn path_for(&mut self, name: &str) -> Result<PathBuf, CliError> {
        if name.is_empty()
            || name.contains(['/', '\\', '\n', '\r'])
            || name == "."
            || name == ".."
            || name == MARKER_FILE
        {
            return Err(CliError::output(format!(
                "invalid output file name `{name}`"
            )));
        }
        if !self.files.iter().any(|f| f == name) {
            let marker = self.tmp.join(MARKER_FILE);
            fs::OpenOptions::new()
                .append(true)
                .open(&marker)
                .and_then(|mut f| writeln!(f, "name {name}"))
                .map_err(|e| CliError::io("cannot write", &marker, &e))?;
            self.files.push(name.to_string());
        }
        Ok(self.tmp.join(name))
    }

    /// Leave out file `name` after all (a figure that could not be drawn): delete it if it was
    /// written and drop it from [`OutputDir::files`].
    pub fn forget(&mut self, name: &str) {
        if let Some(i) = self.files.iter().position(|f| f == name) {
            self.files.remove(i);
            let _ = fs::remove_file(self.tmp.join(name));
        }
    }

    /// Names of the files written so far, in order.
    pub fn files(&self) -> &[String] {
        &self.files
    }

    /// Write raw bytes to `name`.
    pub fn write_bytes(&mut self, name: &str, bytes: &[u8]) -> Result<(), CliError> {
        let path = self.path_for(name)?;
        fs::write(&path, bytes).map_err(|e| CliError::io("cannot write", &path, &e))
    }

    /// Write `table` to `name` as plain CSV (the provenance is the stamp of the JSON file
    /// written beside it).
    pub fn write_csv(&mut self, name: &str, table: &CsvTable) -> Result<(), CliError> {
        self.write_bytes(name, table.to_text().as_bytes())
    }

    /// Write `payload` to `name` as pretty JSON with the stamp keys added at the top level.
    pub fn write_json<T: Serialize>(
        &mut self,
        name: &str,
        stamp: &Stamp,
        payload: &T,
    ) -> Result<(), CliError> {
        let doc = stamp.document(payload)?;
        self.write_bytes(name, json_text(&doc).as_bytes())
    }

    /// Move the finished directory into place, replacing a previous squeal output there (the
    /// previous output is moved aside, the new one moved in, the previous one deleted; if it
    /// cannot be deleted it is put back and the run fails). Returns the final path.
    pub fn commit(mut self) -> Result<PathBuf, CliError> {
        self.write_manifest()?;
        check_replaceable(&self.target)?;
        let old = if fs::symlink_metadata(&self.target).is_ok() {
            let name = self
                .target
                .file_name()
                .unwrap_or_default()
                .to_string_lossy();
            let old = self.tmp.with_file_name(format!(
                ".{name}.old-{}-{}",
                std::process::id(),
                self.token
            ));
            self.set_live_old(Some(&old));
            fs::rename(&self.target, &old).map_err(|e| {
                self.set_live_old(None);
                CliError::io("cannot move aside old output", &self.target, &e)
            })?;
            Some(old)
        } else {
            None
        };
        if let Err(e) = fs::rename(&self.tmp, &self.target) {
            if let Some(old) = &old {
                // Put the previous results back; the new ones are removed by Drop.
                let _ = fs::rename(old, &self.target);
            }
            self.set_live_old(None);
            return Err(CliError::io("cannot move results into", &self.target, &e));
        }
        if let Some(old) = &old {
            match remove_previous(old, &self.target) {
                Removal::Done => {}
                Removal::Untouched(e) => {
                    // nothing of it deleted: the previous output back in place, the new
                    // results back in the temporary directory (removed by Drop)
                    let back = fs::rename(&self.target, &self.tmp)
                        .and_then(|_| fs::rename(old, &self.target));
                    self.set_live_old(None);
                    return match back {
                        Ok(()) => Err(CliError::output(format!(
                            "--out `{}`: cannot delete the previous output ({e}); it is kept as it was, and the new results are not written",
                            self.target.display()
                        ))),
                        Err(e2) => Err(CliError::output(format!(
                            "--out `{}`: cannot delete the previous output ({e}), nor put it back ({e2}): it is in `{}`",
                            self.target.display(),
                            old.display()
                        ))),
                    };
                }
                Removal::Partly(e) => eprintln!(
                    "warning: the previous output of `{}`, moved aside to `{}`, could not be deleted entirely ({e}); delete it by hand",
                    self.target.display(),
                    old.display()
                ),
            }
        }
        self.committed = true;
        lock_live().retain(|l| l.tmp != self.tmp);
        self.lock = None;
        Ok(self.target.clone())
    }

    /// Record (or clear) the previous output a commit has moved aside, for the signal handler.
    fn set_live_old(&self, old: Option<&Path>) {
        if let Some(l) = lock_live().iter_mut().find(|l| l.tmp == self.tmp) {
            l.old = old.map(Path::to_path_buf);
        }
    }
}

impl OutputDir {
    /// Write the manifest: every file of the run with its size and content hash.
    fn write_manifest(&self) -> Result<(), CliError> {
        let mut text = format!(
            "{MANIFEST_HEAD}, written by {} run {}: squeal replaces this directory only while it holds exactly these files, unchanged\n",
            software_id(),
            self.token
        );
        for name in &self.files {
            let path = self.tmp.join(name);
            let (size, hash) =
                content_hash(&path).map_err(|e| CliError::io("cannot read back", &path, &e))?;
            text.push_str(&format!("file {size} {hash:016x} {name}\n"));
        }
        let marker = self.tmp.join(MARKER_FILE);
        fs::write(&marker, text).map_err(|e| CliError::io("cannot write", &marker, &e))
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.committed {
            let mut live = lock_live();
            self.lock = None;
            remove_temporary(&self.tmp, &self.made_parents);
            live.retain(|l| l.tmp != self.tmp);
        }
    }
}

/// How far deleting a previous output moved aside got.
enum Removal {
    Done,
    /// Nothing was deleted (the first deletion failed).
    Untouched(io::Error),
    /// Some of it was deleted.
    Partly(io::Error),
}

/// Delete `old`, the previous output of `target` moved aside (its entries checked by
/// [`check_replaceable`]: regular files and the marker), the marker last.
fn remove_previous(old: &Path, target: &Path) -> Removal {
    let _ = target;
    #[cfg(test)]
    if test_hooks::removal_fails(target) {
        return Removal::Untouched(io::Error::from(io::ErrorKind::PermissionDenied));
    }
    let entries: Vec<PathBuf> = match fs::read_dir(old) {
        Ok(rd) => rd.flatten().map(|e| e.path()).collect(),
        Err(e) => return Removal::Untouched(e),
    };
    let mut deleted = false;
    for p in entries.iter().filter(|p| !p.ends_with(MARKER_FILE)) {
        if let Err(e) = fs::remove_file(p) {
            return if deleted {
                Removal::Partly(e)
            } else {
                Removal::Untouched(e)
            };
        }
        deleted = true;
    }
    let marker = old.join(MARKER_FILE);
    if fs::symlink_metadata(&marker).is_ok() {
        if let Err(e) = fs::remove_file(&marker) {
            return if deleted {
                Removal::Partly(e)
            } else {
                Removal::Untouched(e)
            };
        }
    }
    match fs::remove_dir(old) {
        Ok(()) => Removal::Done,
        Err(e) => Removal::Partly(e),
    }
}

/// Whether this process may delete entries of the directory `dir`: write and search
/// permission for its effective user on a writable file system (`faccessat(W_OK | X_OK,
/// AT_EACCESS)`).
fn may_delete_in(dir: &Path) -> io::Result<()> {
    #[cfg(test)]
    if test_hooks::removal_denied(dir) {
        return Err(io::Error::from(io::ErrorKind::PermissionDenied));
    }
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        let c = std::ffi::CString::new(dir.as_os_str().as_bytes())
            .map_err(|e| io::Error::new(io::ErrorKind::InvalidInput, e))?;
        // SAFETY: a NUL-terminated path that outlives the call.
        let r = unsafe {
            libc::faccessat(
                libc::AT_FDCWD,
                c.as_ptr(),
                libc::W_OK | libc::X_OK,
                libc::AT_EACCESS,
            )
        };
        if r != 0 {
            return Err(io::Error::last_os_error());
        }
    }
    Ok(())
}

/// `Ok` if `target` does not exist, or is a directory that is empty or holds exactly the files
/// its squeal manifest lists, unchanged, which this process may delete.
fn check_replaceable(target: &Path) -> Result<(), CliError> {
    let meta = match fs::symlink_metadata(target) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(CliError::io("cannot inspect", target, &e)),
    };
    let shown = target.display();
    if meta.file_type().is_symlink() {
        let to = fs::read_link(target).map_or(String::new(), |l| format!(" to `{}`", l.display()));
        return Err(CliError::output(format!(
            "--out `{shown}` is a symbolic link{to}; squeal replaces an output directory as a whole and does not follow a link to do so — give the directory's own path"
        )));
    }
    if !meta.is_dir() {
        return Err(CliError::output(format!(
            "--out `{shown}` exists and is not a directory"
        )));
    }
    let mut names: Vec<String> = Vec::new();
    for e in fs::read_dir(target).map_err(|e| CliError::io("cannot read directory", target, &e))? {
        let e = e.map_err(|e| CliError::io("cannot read directory", target, &e))?;
        names.push(e.file_name().to_string_lossy().into_owned());
    }
    if names.is_empty() {
        return Ok(());
    }
    names.sort();
    let marker = target.join(MARKER_FILE);
    if !names.iter().any(|n| n == MARKER_FILE) {
        return Err(CliError::output(format!(
            "--out `{shown}` exists and was not written by squeal (no {MARKER_FILE} manifest); refusing to replace it — choose another --out or remove it"
        )));
    }
    let text = read_marker(&marker).map_err(|e| {
        CliError::output(format!(
            "`{}` is not a squeal manifest ({e}); refusing to replace the directory",
            marker.display()
        ))
    })?;
    let Some(listed) = parse_manifest(&text) else {
        return Err(CliError::output(format!(
            "--out `{shown}`: its {MARKER_FILE} lists no files (written by an older squeal, or copied there); refusing to replace the directory — choose another --out or remove it"
        )));
    };
    for n in names.iter().filter(|n| *n != MARKER_FILE) {
        let path = target.join(n);
        let Some((_, size, hash)) = listed.iter().find(|(l, _, _)| l == n) else {
            return Err(CliError::output(format!(
                "--out `{shown}` holds `{n}`, which squeal did not write; refusing to replace the directory — move `{n}` out or choose another --out"
            )));
        };
        let is_file = fs::symlink_metadata(&path).is_ok_and(|m| m.is_file());
        let same = is_file && content_hash(&path).is_ok_and(|got| got == (*size, *hash));
        if !same {
            return Err(CliError::output(format!(
                "--out `{shown}`: `{n}` was changed since squeal wrote it; refusing to replace the directory — move `{n}` out or choose another --out"
            )));
        }
    }
    may_delete_in(target).map_err(|e| {
        CliError::output(format!(
            "--out `{shown}`: squeal may not delete the previous output's files there ({e}); refusing to replace it — make the directory writable or choose another --out"
        ))
    })
}

/// Failures the tests inject where they cannot be made for real (running as root, which may
/// delete anything).
#[cfg(test)]
pub(crate) mod test_hooks {
    use std::path::{Path, PathBuf};
    use std::sync::Mutex;

    static DENIED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
    static FAILING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

    /// Deleting files in `dir` is not permitted ([`super::may_delete_in`]).
    pub fn deny_removal(dir: &Path) {
        DENIED.lock().unwrap().push(dir.to_path_buf());
    }
    /// Deleting the previous output of `target` fails after the permission check passed.
    pub fn fail_removal(target: &Path) {
        FAILING.lock().unwrap().push(target.to_path_buf());
    }
    pub(super) fn removal_denied(dir: &Path) -> bool {
        DENIED.lock().unwrap().iter().any(|d| d == dir)
    }
    pub(super) fn removal_fails(target: &Path) -> bool {
        FAILING.lock().unwrap().iter().any(|d| d == target)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stamp::test_stamp as stamp;

    fn scratch(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("squeal-output-test-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    fn listing(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    /// Regression (a race between concurrent runs): a failing run removes the parent it made
    /// once that is empty, which it can be just after another run's `create_dir_all`; the
    /// other run's lock then found no directory to open its file in. The lock makes the parent
    /// again, and holds it from then on.
    #[test]
    fn the_lock_makes_its_parent_again_when_another_run_removed_it() {
        let root = scratch("vanished-parent");
        let parent = root.join("squeal-out");
        let target = parent.join("map");
        // the state the other run leaves: the parent made and removed again
        fs::create_dir(&parent).unwrap();
        fs::remove_dir(&parent).unwrap();
        let lock = TargetLock::acquire(&target, &parent, "map").unwrap();
        assert!(lock.path.is_file(), "{}", lock.path.display());
        assert!(
            fs::remove_dir(&parent).is_err(),
            "the lock file keeps the parent"
        );
        drop(lock);
        let _ = fs::remove_dir_all(&root);
    }

    /// Regression: `--out /proc/x` reported "cannot create directory `/proc/.x.tmp-…`".
    #[test]
    fn an_unwritable_parent_is_reported_by_the_users_path() {
        let e = OutputDir::create(Path::new("/proc/x")).unwrap_err();
        let m = e.to_string();
        assert!(
            m.starts_with("--out `/proc/x`: cannot create the output directory in `/proc`: "),
            "{m}"
        );
        assert!(!m.contains(".tmp-"), "{m}");
    }

    #[test]
    fn commit_moves_files_into_place_and_replaces_previous_output() {
        let root = scratch("commit");
        let target = root.join("out");
        let mut d = OutputDir::create(&target).unwrap();
        d.write_bytes("a.txt", b"one").unwrap();
        assert!(!target.exists(), "nothing visible before commit");
        assert_eq!(d.commit().unwrap(), target);
        assert_eq!(fs::read(target.join("a.txt")).unwrap(), b"one");

        let mut d = OutputDir::create(&target).unwrap();
        d.write_json("b.json", &stamp(), &serde_json::json!({"k": 1}))
            .unwrap();
        d.commit().unwrap();
        assert_eq!(listing(&target), vec![MARKER_FILE, "b.json"]);
        assert_eq!(listing(&root), vec!["out"], "no temporary dirs left");
        fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn failure_leaves_no_partial_output_and_keeps_previous() {
        let root = scratch("fail");
        let target = root.join("out");
        let mut d = OutputDir::create(&target).unwrap();
        d.write_bytes("old.csv", b"old").unwrap();
        d.commit().unwrap();

        let run = || -> Result<PathBuf, CliError> {
            let mut d = OutputDir::create(&target)?;
            d.write_bytes("new.csv", b"partial")?;
            Err(CliError::analysis("no operating point"))?;
            d.commit()
        };
        assert!(run().is_err());
        assert_eq!(listing(&target), vec![MARKER_FILE, "old.csv"]);
        assert_eq!(listing(&root), vec!["out"]);

        // A fresh target that fails never appears at all, nor do parents created for it.
        let fresh = root.join("a/b/fresh");
        {
            let mut d = OutputDir::create(&fresh).unwrap();
            d.write_bytes("x", b"1").unwrap();
            assert!(root.join("a/b").is_dir());
        }
        assert!(!root.join("a").exists());
        assert_eq!(listing(&root), vec!["out"]);
        fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn refuses_to_replace_foreign_directories_and_files() {
        let root = scratch("foreign");
        let foreign = root.join("mine");
        fs::create_dir(&foreign).unwrap();
        fs::write(foreign.join("thesis.tex"), b"precious").unwrap();
        let e = OutputDir::create(&foreign).unwrap_err();
        assert!(e.message.contains("not written by squeal"), "{e}");
        let file = root.join("file");
        fs::write(&file, b"x").unwrap();
        assert!(OutputDir::create(&file)
            .unwrap_err()
            .message
            .contains("not a directory"));
        assert!(OutputDir::create(Path::new(".")).is_err());
        // An empty existing directory is fine.
        let empty = root.join("empty");
        fs::create_dir(&empty).unwrap();
        let mut d = OutputDir::create(&empty).unwrap();
        assert!(d.path_for("../escape").is_err());
        d.write_bytes("f", b"1").unwrap();
        d.commit().unwrap();
        assert_eq!(fs::read(foreign.join("thesis.tex")).unwrap(), b"precious");
        fs::remove_dir_all(&root).unwrap();
    }

    /// A rerun into an output directory keeps every file squeal did not write: it refuses,
    /// naming the file, instead of deleting it (`my_notes.txt`, a copied marker next to
    /// `thesis.tex`, an edited result).
    #[test]
    fn rerun_never_deletes_a_file_squeal_did_not_write() {
        let root = scratch("rerun");
        let target = root.join("d");
        let run = |body: &[u8]| -> Result<PathBuf, CliError> {
            let mut d = OutputDir::create(&target)?;
            d.write_bytes("map.csv", body)?;
            d.write_bytes("map.json", b"{}")?;
            d.commit()
        };
        run(b"one").unwrap();
        let manifest = fs::read_to_string(target.join(MARKER_FILE)).unwrap();
        assert!(
            manifest.contains(" map.csv") && manifest.contains(" map.json"),
            "{manifest}"
        );
        run(b"two").unwrap();
        assert_eq!(
            fs::read(target.join("map.csv")).unwrap(),
            b"two",
            "own output replaced"
        );

        fs::write(target.join("my_notes.txt"), b"notes").unwrap();
        let e = run(b"three").unwrap_err().to_string();
        assert!(
            e.contains("holds `my_notes.txt`, which squeal did not write"),
            "{e}"
        );
        assert_eq!(fs::read(target.join("my_notes.txt")).unwrap(), b"notes");
        assert_eq!(fs::read(target.join("map.csv")).unwrap(), b"two");
        fs::remove_file(target.join("my_notes.txt")).unwrap();

        fs::write(target.join("map.csv"), b"edited by hand").unwrap();
        let e = run(b"four").unwrap_err().to_string();
        assert!(
            e.contains("`map.csv` was changed since squeal wrote it"),
            "{e}"
        );
        assert_eq!(fs::read(target.join("map.csv")).unwrap(), b"edited by hand");

        // the marker copied into a user's directory does not make squeal delete it
        let thesis = root.join("thesis");
        fs::create_dir(&thesis).unwrap();
        fs::write(thesis.join("thesis.tex"), b"precious").unwrap();
        fs::copy(target.join(MARKER_FILE), thesis.join(MARKER_FILE)).unwrap();
        let e = OutputDir::create(&thesis).unwrap_err().to_string();
        assert!(
            e.contains("holds `thesis.tex`, which squeal did not write"),
            "{e}"
        );
        // an old-style marker (no file list) is refused too
        fs::write(thesis.join(MARKER_FILE), "written by squeal 0.1.0\n").unwrap();
        let e = OutputDir::create(&thesis).unwrap_err().to_string();
        assert!(e.contains("lists no files"), "{e}");
        // a subdirectory is never squeal's
        let sub = root.join("sub");
        {
            let mut d = OutputDir::create(&sub).unwrap();
            d.write_bytes("a", b"1").unwrap();
            d.commit().unwrap();
        }
        fs::create_dir(sub.join("inner")).unwrap();
        let e = OutputDir::create(&sub).unwrap_err().to_string();
        assert!(e.contains("holds `inner`"), "{e}");
        assert_eq!(fs::read(thesis.join("thesis.tex")).unwrap(), b"precious");
        fs::remove_dir_all(&root).unwrap();
    }

    /// A dead process id: larger than any pid_max.
    const DEAD: u32 = 4_194_399;

    /// A leftover temporary of a dead run: its marker names `token` and lists `listed`; the
    /// files `present` are in it.
    fn leftover_dir(
        root: &Path,
        name: &str,
        token: &str,
        listed: &[&str],
        present: &[&str],
    ) -> PathBuf {
        let d = root.join(name);
        fs::create_dir(&d).unwrap();
        let mut marker = format!("{WRITING_HEAD} run {token}\n");
        for l in listed {
            marker.push_str(&format!("name {l}\n"));
        }
        fs::write(d.join(MARKER_FILE), marker).unwrap();
        for f in present {
            fs::write(d.join(f), b"partial").unwrap();
        }
        d
    }

    #[test]
    fn stale_temporaries_of_dead_processes_are_swept() {
        let root = scratch("stale");
        let token = "0123456789abcdef";
        let dead = leftover_dir(
            &root,
            &format!(".m.tmp-{DEAD}-{token}"),
            token,
            &["time_history.csv", "spectrum.csv"],
            &["time_history.csv"],
        );
        // the same name pattern without the marker is not squeal's: kept
        let foreign = root.join(format!(".m.tmp-{DEAD}-fedcba9876543210"));
        fs::create_dir(&foreign).unwrap();
        // a live process's temporary (ours) is kept
        let live = root.join(format!(".m.tmp-{}-{token}", std::process::id()));
        fs::create_dir(&live).unwrap();
        fs::write(
            live.join(MARKER_FILE),
            format!("{WRITING_HEAD} run {token}\n"),
        )
        .unwrap();
        // another target's leftover is left to the runs writing that target
        let other = leftover_dir(&root, &format!(".n.tmp-{DEAD}-{token}"), token, &[], &[]);
        let d = OutputDir::create(&root.join("m")).unwrap();
        drop(d);
        assert!(!dead.exists());
        assert!(foreign.exists() && live.exists() && other.exists());
        assert_eq!(
            leftover("m", &format!(".m.tmp-12-{token}")),
            Some(Leftover::Temporary { pid: 12, token })
        );
        assert_eq!(
            leftover("m", &format!(".m.old-12-{token}")),
            Some(Leftover::MovedAside { pid: 12 })
        );
        assert_eq!(leftover("m", &format!("m.tmp-12-{token}")), None);
        assert_eq!(leftover("m", &format!(".m.tmp-x-{token}")), None);
        assert_eq!(leftover("m", ".m.tmp-12-3"), None);
        assert_eq!(leftover("m", &format!(".mm.tmp-12-{token}")), None);
        fs::remove_dir_all(&root).unwrap();
    }

    /// The stale-run cleanup trusts no name: a user's `.d.tmp-4194300-0/` with a file named
    /// `.squeal-output` beside `thesis.tex` is kept, and so is a leftover of the right form
    /// whose marker names another run or that holds a file its run did not write.
    #[test]
    fn the_cleanup_deletes_only_what_a_dead_run_wrote() {
        let root = scratch("stale-trust");
        let token = "00000000deadbeef";
        let user = root.join(".d.tmp-4194300-0");
        fs::create_dir(&user).unwrap();
        fs::write(
            user.join(MARKER_FILE),
            "squeal output directory (being written)\n",
        )
        .unwrap();
        fs::write(user.join("thesis.tex"), b"precious").unwrap();
        let wrong_token = leftover_dir(
            &root,
            &format!(".d.tmp-{DEAD}-{token}"),
            "1111111111111111",
            &["map.csv"],
            &["map.csv"],
        );
        let unlisted = leftover_dir(
            &root,
            &format!(".d.tmp-{}-{token}", DEAD - 1),
            token,
            &["map.csv"],
            &["map.csv", "thesis.tex"],
        );
        let copied = root.join(format!(".d.tmp-{}-{token}", DEAD - 2));
        fs::create_dir(&copied).unwrap();
        fs::write(copied.join("thesis.tex"), b"precious").unwrap();
        // a finished manifest copied next to a file it does not list
        fs::write(
            copied.join(MARKER_FILE),
            format!("{MANIFEST_HEAD}, written by squeal run {token}: x\nfile 1 0 a\n"),
        )
        .unwrap();
        drop(OutputDir::create(&root.join("d")).unwrap());
        for d in [&user, &wrong_token, &unlisted, &copied] {
            assert!(d.exists(), "{} deleted", d.display());
        }
        assert_eq!(fs::read(user.join("thesis.tex")).unwrap(), b"precious");
        assert_eq!(fs::read(copied.join("thesis.tex")).unwrap(), b"precious");
        fs::remove_dir_all(&root).unwrap();
    }

    /// A previous output an interrupted commit had moved aside is put back when the target is
    /// missing (killed between the two renames), and removed when the target holds the newer
    /// results (killed before deleting it).
    #[test]
    fn a_previous_output_moved_aside_is_restored_or_removed() {
        let root = scratch("moved-aside");
        let target = root.join("d");
        let mut d = OutputDir::create(&target).unwrap();
        d.write_bytes("map.csv", b"old results").unwrap();
        d.commit().unwrap();
        let aside = root.join(format!(".d.old-{DEAD}-0123456789abcdef"));
        fs::rename(&target, &aside).unwrap();
        drop(OutputDir::create(&target).unwrap());
        assert!(!aside.exists());
        assert_eq!(fs::read(target.join("map.csv")).unwrap(), b"old results");
        // the target holds newer results: the copy moved aside is superseded
        let copy = root.join("copy");
        fs::create_dir(&copy).unwrap();
        for f in [MARKER_FILE, "map.csv"] {
            fs::copy(target.join(f), copy.join(f)).unwrap();
        }
        fs::rename(&copy, &aside).unwrap();
        drop(OutputDir::create(&target).unwrap());
        assert!(!aside.exists());
        assert_eq!(listing(&root), vec!["d"]);
        fs::remove_dir_all(&root).unwrap();
    }

    /// A previous output this process may not delete (a write-protected `--out`, simulated:
    /// the tests may run as root, who may delete anything) is refused before anything moves:
    /// no hidden copy is left for a later cleanup to delete as garbage.
    #[test]
    fn a_previous_output_that_cannot_be_deleted_is_refused_before_anything_moves() {
        let root = scratch("protected");
        let target = root.join("d");
        let mut d = OutputDir::create(&target).unwrap();
        d.write_bytes("map.csv", b"old results").unwrap();
        d.commit().unwrap();
        test_hooks::deny_removal(&target);
        let e = OutputDir::create(&target).unwrap_err().to_string();
        assert!(
            e.starts_with("--out `")
                && e.contains("may not delete the previous output's files there"),
            "{e}"
        );
        assert_eq!(listing(&root), vec!["d"]);
        assert_eq!(fs::read(target.join("map.csv")).unwrap(), b"old results");

        // made write-protected while the run computed: refused at commit, nothing moved
        let other = root.join("e");
        let mut d = OutputDir::create(&other).unwrap();
        d.write_bytes("map.csv", b"old").unwrap();
        d.commit().unwrap();
        let mut d = OutputDir::create(&other).unwrap();
        d.write_bytes("map.csv", b"new").unwrap();
        test_hooks::deny_removal(&other);
        assert!(d.commit().is_err());
        assert_eq!(fs::read(other.join("map.csv")).unwrap(), b"old");
        assert_eq!(listing(&root), vec!["d", "e"]);
        fs::remove_dir_all(&root).unwrap();
    }

    /// Deleting the previous output fails after the swap (the permission check passed): the
    /// previous output is put back whole and the run fails; nothing is left hidden.
    #[test]
    fn a_failed_deletion_puts_the_previous_output_back() {
        let root = scratch("swap-back");
        let target = root.join("d");
        let mut d = OutputDir::create(&target).unwrap();
        d.write_bytes("map.csv", b"old results").unwrap();
        d.commit().unwrap();
        let mut d = OutputDir::create(&target).unwrap();
        d.write_bytes("map.csv", b"new results").unwrap();
        test_hooks::fail_removal(&target);
        let e = d.commit().unwrap_err().to_string();
        assert!(e.contains("cannot delete the previous output"), "{e}");
        assert!(e.contains("it is kept as it was"), "{e}");
        assert_eq!(fs::read(target.join("map.csv")).unwrap(), b"old results");
        assert_eq!(listing(&root), vec!["d"]);
        fs::remove_dir_all(&root).unwrap();
    }

    /// Two runs into one target: the second refuses at once, naming the process that holds
    /// the lock; once the first is done the lock file is gone and the target free.
    #[test]
    fn a_second_run_into_the_same_target_refuses_plainly() {
        let root = scratch("lock");
        let target = root.join("d");
        let first = OutputDir::create(&target).unwrap();
        let e = OutputDir::create(&target).unwrap_err().to_string();
        assert_eq!(
            e,
            format!(
                "--out `{}`: another squeal run (process {}) is writing it; wait for it to finish or choose another --out",
                target.display(),
                std::process::id()
            )
        );
        // another target in the same parent is not affected
        drop(OutputDir::create(&root.join("other")).unwrap());
        first.commit().unwrap();
        assert_eq!(listing(&root), vec!["d"], "the lock file is removed");
        let mut again = OutputDir::create(&target).unwrap();
        again.write_bytes("a", b"1").unwrap();
        again.commit().unwrap();
        fs::remove_dir_all(&root).unwrap();
    }

    /// A symbolic link given as `--out` is refused as what it is, not as "not a directory".
    #[cfg(unix)]
    #[test]
    fn a_symlinked_target_is_named_a_symlink() {
        let root = scratch("symlink");
        let real = root.join("real");
        fs::create_dir(&real).unwrap();
        let link = root.join("link");
        std::os::unix::fs::symlink(&real, &link).unwrap();
        let e = OutputDir::create(&link).unwrap_err().to_string();
        assert!(
            e.starts_with(&format!(
                "--out `{}` is a symbolic link to `{}`",
                link.display(),
                real.display()
            )),
            "{e}"
        );
        assert!(!e.contains("not a directory"), "{e}");
        fs::remove_dir_all(&root).unwrap();
    }

    /// A figure left out after all is neither in the file list nor in the directory.
    #[test]
    fn a_forgotten_file_is_not_committed() {
        let root = scratch("forget");
        let target = root.join("d");
        let mut d = OutputDir::create(&target).unwrap();
        d.write_bytes("map.csv", b"1").unwrap();
        d.write_bytes("map.png", b"partial").unwrap();
        d.forget("map.png");
        assert_eq!(d.files(), ["map.csv"]);
        d.commit().unwrap();
        assert_eq!(listing(&target), vec![MARKER_FILE, "map.csv"]);
        fs::remove_dir_all(&root).unwrap();
    }
}
