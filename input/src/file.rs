//! Reading a text file a user names (a parameter file, each `base` of one, a state file):
//! regular files of bounded size only ([`read_text_file`]).

use std::io::Read as _;
use std::path::Path;

use crate::echo::echo;

/// Largest file [`read_text_file`] reads: 16 MiB (a parameter file is a few kB; a state file a
/// few hundred bytes per DOF).
pub const MAX_FILE_BYTES: u64 = 16 << 20;

/// A file that [`read_text_file`] refused or could not read. `Display` is one line naming the
/// file, what it was read as, and the reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FileError {
    /// The operating system could not stat, open or read the file.
    #[error("{path}: cannot read {what}: {message}")]
    Io {
        path: String,
        what: String,
        message: String,
    },
    /// A directory, FIFO, socket or device (refused before opening: reading it could block or
    /// never end).
    #[error("{path}: cannot read {what}: it is a {kind}, not a regular file")]
    NotRegular {
        path: String,
        what: String,
        kind: &'static str,
    },
    /// Larger than the limit ([`MAX_FILE_BYTES`]). `size` is the size found (at least
    /// `limit + 1` if the file grew while it was read).
    #[error("{path}: cannot read {what}: it has {size} bytes, more than the limit of {limit} bytes ({} MiB)", limit >> 20)]
    TooLarge {
        path: String,
        what: String,
        size: u64,
        limit: u64,
    },
    /// Not valid UTF-8.
    #[error("{path}: cannot read {what}: not UTF-8 text (invalid byte at offset {offset})")]
    NotUtf8 {
        path: String,
        what: String,
        offset: usize,
    },
}

impl FileError {
    /// The file's path as shown in the message.
    pub fn path(&self) -> &str {
        match self {
            FileError::Io { path, .. }
            | FileError::NotRegular { path, .. }
            | FileError::TooLarge { path, .. }
            | FileError::NotUtf8 { path, .. } => path,
        }
    }

    /// The message without its leading `PATH: ` (for a caller that names the file itself, e.g.
    /// ``--params `p.toml`: cannot read parameter file: …``).
    pub fn reason(&self) -> String {
        let full = self.to_string();
        full.strip_prefix(self.path())
            .and_then(|r| r.strip_prefix(": "))
            .map_or(full.clone(), str::to_string)
    }
}

/// The kind of a non-regular file, for messages.
fn file_kind(t: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if t.is_fifo() {
            return "FIFO (named pipe)";
        }
        if t.is_char_device() {
            return "character device";
        }
        if t.is_block_device() {
            return "block device";
        }
        if t.is_socket() {
            return "socket";
        }
    }
    if t.is_dir() {
        "directory"
    } else {
        "special file"
    }
}

/// Read the UTF-8 text file `path` (`what` names it in messages: "parameter file", "state
/// file"), refusing anything but a regular file and anything larger than [`MAX_FILE_BYTES`].
/// The file type and size are checked from the path's metadata before the file is opened, so a
/// FIFO never blocks and `/dev/zero` is never read; the read itself is capped as well, in case
/// the file grows or is swapped in between.
pub fn read_text_file(path: &Path, what: &str) -> Result<String, FileError> {
    read_text_file_limited(path, what, MAX_FILE_BYTES)
}

fn read_text_file_limited(path: &Path, what: &str, limit: u64) -> Result<String, FileError> {
    let shown = || echo(&path.display().to_string()).into_owned();
    let io = |e: std::io::Error| FileError::Io {
        path: shown(),
        what: what.to_string(),
        message: e.to_string(),
    };
    let check = |meta: &std::fs::Metadata| {
        if !meta.is_file() {
            return Err(FileError::NotRegular {
                path: shown(),
                what: what.to_string(),
                kind: file_kind(meta.file_type()),
            });
        }
        if meta.len() > limit {
            return Err(FileError::TooLarge {
                path: shown(),
                what: what.to_string(),
                size: meta.len(),
                limit,
            });
        }
        Ok(())
    };
    check(&std::fs::metadata(path).map_err(io)?)?;
    let file = std::fs::File::open(path).map_err(io)?;
    check(&file.metadata().map_err(io)?)?;
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(FileError::TooLarge {
            path: shown(),
            what: what.to_string(),
            size: bytes.len() as u64,
            limit,
        });
    }
    String::from_utf8(bytes).map_err(|e| FileError::NotUtf8 {
        path: shown(),
        what: what.to_string(),
        offset: e.utf8_error().valid_up_to(),
    })
}
