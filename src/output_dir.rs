//! An atomic output directory.
//!
//! [`OutputDir::create`] makes a hidden temporary sibling of the requested directory
//! (`.NAME.tmp-PID-N` in the same parent, so the final rename never crosses file systems). All
//! files are written there. Only [`OutputDir::commit`], called once the whole analysis has
//! succeeded, moves it into place; dropping an uncommitted `OutputDir` (an error anywhere, `?`)
//! deletes it. An error therefore leaves no partial output behind, and a previous result in the
//! target directory survives a failed run untouched.
//!
//! An existing target directory is replaced only if it is empty or holds exactly what squeal
//! wrote there: the marker file [`MARKER_FILE`] is a manifest listing every file of the run with
//! its size and content hash, and the directory must contain those files, unchanged, and nothing
//! else. A file squeal did not write (a user's notes, a copied marker next to a thesis) or one
//! changed since makes the run refuse with an error naming it, so `--out .` or `--out $HOME` can
//! never delete a user's files.
//!
//! # Interrupted runs
//! The temporary directories of the running process are registered; SIGINT, SIGTERM and SIGHUP
//! ([`install_signal_cleanup`]) remove them and the parents they created before exiting. A run
//! killed without a chance to clean up (SIGKILL, power loss) leaves its `.NAME.tmp-PID-N`; the next
//! run writing into the same parent removes such directories of processes that no longer exist
//! (only ones carrying the squeal marker).
//!

use std::fs;
use std::io;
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

/// Exit code after an interrupting signal (128 + SIGINT, the shell's convention for Ctrl-C).
pub const EXIT_INTERRUPTED: i32 = 130;

/// Temporary directories of this process not yet committed or dropped, with the parent
/// directories each created: what a signal handler removes.
static LIVE: Mutex<Vec<(PathBuf, Vec<PathBuf>)>> = Mutex::new(Vec::new());

fn lock_live() -> std::sync::MutexGuard<'static, Vec<(PathBuf, Vec<PathBuf>)>> {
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
/// directories (and the parents created for them), say so on stderr and exit with
/// [`EXIT_INTERRUPTED`]. Call once, at the start of `main`.
pub fn install_signal_cleanup() {
    let _ = ctrlc::set_handler(|| {
        let live = lock_live();
        for (tmp, parents) in live.iter() {
            remove_temporary(tmp, parents);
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
    if !lines.next()?.starts_with(MANIFEST_HEAD) {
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

/// Whether process `pid` still exists (Linux: `/proc/PID`); `true` where that cannot be told,
/// so nothing of a live run is ever swept.
fn process_alive(pid: u32) -> bool {
    let proc_dir = Path::new("/proc");
    if !proc_dir.join("self").exists() {
        return true;
    }
    proc_dir.join(pid.to_string()).exists()
}

/// The PID in a temporary or set-aside name `.NAME.tmp-PID-N` / `.NAME.old-PID-N`.
fn temporary_pid(name: &str) -> Option<u32> {
    if !name.starts_with('.') {
        return None;
    }
    let (_, tail) = name
        .rsplit_once(".tmp-")
        .or_else(|| name.rsplit_once(".old-"))?;
    let (pid, seq) = tail.split_once('-')?;
    seq.parse::<u64>().ok()?;
    pid.parse().ok()
}

/// Remove, in `parent`, the temporary directories of squeal runs whose process no longer exists
/// (those carrying the squeal marker only). Returns the paths removed.
pub fn sweep_stale_temporaries(parent: &Path) -> Vec<PathBuf> {
    let mut removed = Vec::new();
    let Ok(entries) = fs::read_dir(parent) else {
        return removed;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(pid) = temporary_pid(&name) else {
            continue;
        };
        if pid == std::process::id() || process_alive(pid) {
            continue;
        }
        let path = e.path();
        let is_ours = fs::symlink_metadata(&path).is_ok_and(|m| m.is_dir())
            && path.join(MARKER_FILE).is_file();
        if is_ours && fs::remove_dir_all(&path).is_ok() {
            removed.push(path);
        }
    }
    removed
}

static SEQ: AtomicU64 = AtomicU64::new(0);

/// An output directory being filled; see the module docs for the atomicity rules.
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    tmp: PathBuf,
    /// Parent directories that `create` made (innermost first), removed again if the run fails.
    made_parents: Vec<PathBuf>,
    files: Vec<String>,
    committed: bool,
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
    /// (re)placed, and creates the temporary sibling directory (creating missing parents).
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
        for stale in sweep_stale_temporaries(&parent) {
            eprintln!(
                "note: removed `{}`, left behind by an interrupted squeal run",
                stale.display()
            );
        }
        let tmp = parent.join(format!(
            ".{name}.tmp-{}-{}",
            std::process::id(),
            SEQ.fetch_add(1, Ordering::Relaxed)
        ));
        let dir = OutputDir {
            target: target.to_path_buf(),
            tmp: tmp.clone(),
            made_parents,
            files: Vec::new(),
            committed: false,
        };
        {
            // registered before it exists, so a signal never misses it
            let mut live = lock_live();
            live.push((dir.tmp.clone(), dir.made_parents.clone()));
            // named by the user's path: the temporary one means nothing to them
            fs::create_dir(&tmp).map_err(|e| cannot_create(target, &parent, &e))?;
        }
        let marker = dir.tmp.join(MARKER_FILE);
        fs::write(&marker, format!("{MANIFEST_HEAD} (being written)\n"))
            .map_err(|e| cannot_create(target, &parent, &e))?;
        Ok(dir)
    }

    /// The final directory the results will appear in.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Where a file called `name` is written now (inside the temporary directory), for writers
    /// that need a path (plots). Records `name` in [`OutputDir::files`].
    pub fn path_for(&mut self, name: &str) -> Result<PathBuf, CliError> {
        if name.is_empty()
            || name.contains(['/', '\\'])
            || name == "."
            || name == ".."
            || name == MARKER_FILE
        {
            return Err(CliError::output(format!(
                "invalid output file name `{name}`"
            )));
        }
        if !self.files.iter().any(|f| f == name) {
            self.files.push(name.to_string());
        }
        Ok(self.tmp.join(name))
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

    /// Move the finished directory into place, replacing a previous squeal output there.
    /// Returns the final path.
    pub fn commit(mut self) -> Result<PathBuf, CliError> {
        self.write_manifest()?;
        check_replaceable(&self.target)?;
        let old = if self.target.exists() {
            let name = self
                .target
                .file_name()
                .unwrap_or_default()
                .to_string_lossy();
            let old = self.tmp.with_file_name(format!(
                ".{name}.old-{}-{}",
                std::process::id(),
                SEQ.fetch_add(1, Ordering::Relaxed)
            ));
            fs::rename(&self.target, &old)
                .map_err(|e| CliError::io("cannot move aside old output", &self.target, &e))?;
            Some(old)
        } else {
            None
        };
        if let Err(e) = fs::rename(&self.tmp, &self.target) {
            if let Some(old) = &old {
                // Put the previous results back; the new ones are removed by Drop.
                let _ = fs::rename(old, &self.target);
            }
            return Err(CliError::io("cannot move results into", &self.target, &e));
        }
        self.committed = true;
        lock_live().retain(|(t, _)| t != &self.tmp);
        if let Some(old) = old {
            // The new results are in place; failing to delete the old copy is not an error
            // of this run, but say so rather than leave it silently.
            if let Err(e) = fs::remove_dir_all(&old) {
                eprintln!(
                    "warning: could not remove previous output `{}`: {e}",
                    old.display()
                );
            }
        }
        Ok(self.target.clone())
    }
}

impl OutputDir {
    /// Write the manifest: every file of the run with its size and content hash.
    fn write_manifest(&self) -> Result<(), CliError> {
        let mut text = format!(
            "{MANIFEST_HEAD}, written by {}: squeal replaces this directory only while it holds exactly these files, unchanged\n",
            software_id()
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
            remove_temporary(&self.tmp, &self.made_parents);
            live.retain(|(t, _)| t != &self.tmp);
        }
    }
}

/// `Ok` if `target` does not exist, or is a directory that is empty or carries the squeal marker.
fn check_replaceable(target: &Path) -> Result<(), CliError> {
    let meta = match fs::symlink_metadata(target) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(CliError::io("cannot inspect", target, &e)),
    };
    if !meta.is_dir() {
        return Err(CliError::output(format!(
            "--out `{}` exists and is not a directory",
            target.display()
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
    let shown = target.display();
    let marker = target.join(MARKER_FILE);
    if !names.iter().any(|n| n == MARKER_FILE) {
        return Err(CliError::output(format!(
            "--out `{shown}` exists and was not written by squeal (no {MARKER_FILE} manifest); refusing to replace it — choose another --out or remove it"
        )));
    }
    let text = read_manifest_text(&marker)?;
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
    Ok(())
}

/// The text of a manifest, read with a size bound (a manifest is a few hundred bytes).
fn read_manifest_text(marker: &Path) -> Result<String, CliError> {
    use std::io::Read;
    const LIMIT: u64 = 1 << 20;
    let meta =
        fs::symlink_metadata(marker).map_err(|e| CliError::io("cannot inspect", marker, &e))?;
    if !meta.is_file() || meta.len() > LIMIT {
        return Err(CliError::output(format!(
            "`{}` is not a squeal manifest (not a regular file of at most {LIMIT} bytes); refusing to replace the directory",
            marker.display()
        )));
    }
    let mut text = String::new();
    fs::File::open(marker)
        .and_then(|f| f.take(LIMIT).read_to_string(&mut text))
        .map_err(|e| CliError::io("cannot read", marker, &e))?;
    Ok(text)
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

    /// issue 9: `--out /proc/x` reported "cannot create directory `/proc/.x.tmp-…`".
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
    /// naming the file, instead of deleting it (issue 9: `my_notes.txt`, a copied marker next to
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

    #[test]
    fn stale_temporaries_of_dead_processes_are_swept() {
        let root = scratch("stale");
        // a dead PID: larger than any pid_max
        let dead = root.join(".m.tmp-4194399-0");
        fs::create_dir(&dead).unwrap();
        fs::write(
            dead.join(MARKER_FILE),
            "squeal output directory (being written)\n",
        )
        .unwrap();
        fs::write(dead.join("time_history.csv"), b"partial").unwrap();
        // the same name pattern without the marker is not squeal's: kept
        let foreign = root.join(".notes.tmp-4194399-1");
        fs::create_dir(&foreign).unwrap();
        // a live process's temporary (ours) is kept
        let live = root.join(format!(".m.tmp-{}-99", std::process::id()));
        fs::create_dir(&live).unwrap();
        fs::write(live.join(MARKER_FILE), "x").unwrap();
        let d = OutputDir::create(&root.join("m")).unwrap();
        drop(d);
        let left = listing(&root);
        assert!(!left.contains(&".m.tmp-4194399-0".to_string()), "{left:?}");
        assert!(
            left.contains(&".notes.tmp-4194399-1".to_string()),
            "{left:?}"
        );
        assert!(left.contains(&live.file_name().unwrap().to_string_lossy().into_owned()));
        assert_eq!(temporary_pid(".m.tmp-12-3"), Some(12));
        assert_eq!(temporary_pid(".m.old-12-3"), Some(12));
        assert_eq!(temporary_pid("m.tmp-12-3"), None);
        assert_eq!(temporary_pid(".m.tmp-x-3"), None);
        fs::remove_dir_all(&root).unwrap();
    }
}
