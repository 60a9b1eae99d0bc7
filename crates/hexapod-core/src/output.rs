//! Writing an output file without replacing what it should not (every
//! file hexapod writes: reports, exports, streamed records): a file is
//! written beside its name (`NAME.part`) and renamed over it when whole, so
//! that an interrupted write never leaves a truncated file under the real
//! name — but only where `NAME` is missing or a regular file. A symbolic
//! link is neither followed nor replaced, a device, socket or folder is
//! refused, a named pipe is written into (its reader is waiting for the
//! bytes), and no `.part` file stays behind when a write is refused or
//! fails.

use std::fs::{File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Where an output goes once its target has been looked at.
#[derive(Debug)]
pub enum Target {
    /// `path` is missing or a regular file: write `part`, then rename it.
    Replace {
        /// The output's name.
        path: PathBuf,
        /// Where it is written first.
        part: PathBuf,
    },
    /// `path` is a named pipe: write into it.
    Into {
        /// The pipe.
        path: PathBuf,
    },
}

/// Where a file is written before it is renamed to `path`.
pub fn part_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".part");
    path.with_file_name(name)
}

/// What kind of thing a file type is, in words.
fn kind(t: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
        if t.is_fifo() {
            return "a named pipe";
        }
    }
    if t.is_dir() {
        "a folder"
    } else if t.is_symlink() {
        "a symbolic link"
    } else if t.is_file() {
        "a regular file"
    } else {
        "not a regular file"
    }
}

fn is_fifo(t: &std::fs::FileType) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        t.is_fifo()
    }
    #[cfg(not(unix))]
    {
        let _ = t;
        false
    }
}

fn refuse(message: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, message)
}

/// Look at `path` before anything is written: where the output goes, or
/// why it cannot go there.
pub fn target(path: &Path) -> io::Result<Target> {
    match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => {}
        Err(e) => return Err(e),
        Ok(m) => {
            let t = m.file_type();
            if t.is_symlink() {
                return Err(refuse(
                    "it is a symbolic link, which hexapod neither follows nor replaces: name the file it points to, or remove the link".into(),
                ));
            }
            if is_fifo(&t) {
                return Ok(Target::Into {
                    path: path.to_path_buf(),
                });
            }
            if !t.is_file() {
                return Err(refuse(format!(
                    "it exists and is {}, not a regular file: hexapod does not replace it",
                    kind(&t)
                )));
            }
        }
    }
    let part = part_path(path);
    match std::fs::symlink_metadata(&part) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => {}
        Err(e) => return Err(e),
        // an interrupted write's leftover
        Ok(m) if m.file_type().is_file() => std::fs::remove_file(&part)?,
        Ok(m) => {
            return Err(refuse(format!(
                "'{}' is in the way and is {}, not a regular file",
                part.display(),
                kind(&m.file_type())
            )))
        }
    }
    Ok(Target::Replace {
        path: path.to_path_buf(),
        part,
    })
}

impl Target {
    /// Where a writer that takes a path (a plotting backend) writes.
    pub fn write_path(&self) -> &Path {
        match self {
            Target::Replace { part, .. } => part,
            Target::Into { path } => path,
        }
    }

    /// The file to write into: a new `.part` (never through a link), or
    /// the pipe.
    pub fn open(&self) -> io::Result<File> {
        match self {
            Target::Replace { part, .. } => {
                OpenOptions::new().write(true).create_new(true).open(part)
            }
            Target::Into { path } => OpenOptions::new().write(true).open(path),
        }
    }

    /// The output is whole: the `.part` takes its name.
    pub fn commit(&self) -> io::Result<()> {
        match self {
            Target::Replace { path, part } => {
                std::fs::rename(part, path).inspect_err(|_| self.abandon())
            }
            Target::Into { .. } => Ok(()),
        }
    }

    /// The write failed: remove the `.part`.
    pub fn abandon(&self) {
        if let Target::Replace { part, .. } = self {
            let _ = std::fs::remove_file(part);
        }
    }

    /// Write `bytes` whole, or leave nothing behind.
    pub fn write_all(&self, bytes: &[u8]) -> io::Result<()> {
        let written = self.open().and_then(|mut f| {
            f.write_all(bytes)?;
            f.flush()
        });
        match written {
            Ok(()) => self.commit(),
            Err(e) => {
                self.abandon();
                Err(e)
            }
        }
    }
}

/// Write `bytes` to `path` whole or not at all (see the module's words).
pub fn write(path: &Path, bytes: &[u8]) -> io::Result<()> {
    target(path)?.write_all(bytes)
}

/// A file to stream into under its own name (rows visible as they are
/// written, as a live log wants): created or truncated where `path` is
/// missing or a regular file, written into where it is a named pipe, and
/// refused — untouched — where it is a link, a folder, a socket or a device.
pub fn open_streaming(path: &Path) -> io::Result<File> {
    match target(path)? {
        Target::Into { path } => OpenOptions::new().write(true).open(path),
        Target::Replace { path, .. } => OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(true)
            .open(path),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh folder of the system's temporary one, removed with what it
    /// holds when the test ends (passing or not).
    struct Scratch(PathBuf);

    impl std::ops::Deref for Scratch {
        type Target = Path;
        fn deref(&self) -> &Path {
            &self.0
        }
    }

    impl Drop for Scratch {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    fn fresh(name: &str) -> Scratch {
        let dir =
            std::env::temp_dir().join(format!("hexapod-output-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    fn no_part(dir: &Path) -> bool {
        std::fs::read_dir(dir)
            .unwrap()
            .flatten()
            .all(|e| !e.file_name().to_string_lossy().ends_with(".part"))
    }

    #[test]
    fn a_missing_or_regular_target_is_written_whole_and_a_leftover_part_goes() {
        let dir = fresh("regular");
        let out = dir.join("a.txt");
        write(&out, b"one").unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), b"one");
        std::fs::write(part_path(&out), b"left by an interrupted write").unwrap();
        write(&out, b"two").unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), b"two");
        assert!(no_part(&dir));
    }

    #[cfg(unix)]
    #[test]
    fn links_folders_sockets_and_devices_are_refused_untouched() {
        let dir = fresh("refused");
        let file = dir.join("file.txt");
        std::fs::write(&file, b"keep").unwrap();
        let link = dir.join("link.txt");
        std::os::unix::fs::symlink(&file, &link).unwrap();
        let dangling = dir.join("dangling.txt");
        std::os::unix::fs::symlink(dir.join("nowhere"), &dangling).unwrap();
        let folder = dir.join("folder");
        std::fs::create_dir(&folder).unwrap();
        let socket = dir.join("socket");
        let _listener = std::os::unix::net::UnixListener::bind(&socket).unwrap();
        let cases = [
            (link.clone(), "symbolic link"),
            (dangling.clone(), "symbolic link"),
            (folder.clone(), "a folder"),
            (socket.clone(), "a socket"),
            (PathBuf::from("/dev/null"), "a character device"),
        ];
        for (path, words) in &cases {
            let before = std::fs::symlink_metadata(path).unwrap().file_type();
            let err = write(path, b"new").unwrap_err();
            assert!(err.to_string().contains(words), "{}: {err}", path.display());
            assert_eq!(std::fs::symlink_metadata(path).unwrap().file_type(), before);
        }
        // the link's file and the dangling link's target are untouched
        assert_eq!(std::fs::read(&file).unwrap(), b"keep");
        assert!(!dir.join("nowhere").exists());
        assert!(no_part(&dir));
        // a `.part` that is a link is in the way, not followed
        let out = dir.join("out.txt");
        std::os::unix::fs::symlink(&file, part_path(&out)).unwrap();
        assert!(write(&out, b"new").is_err());
        assert_eq!(std::fs::read(&file).unwrap(), b"keep");
        assert!(!out.exists());
    }

    #[cfg(unix)]
    #[test]
    fn streaming_truncates_a_file_and_refuses_a_link() {
        let dir = fresh("streaming");
        let file = dir.join("rows.csv");
        std::fs::write(&file, b"old rows").unwrap();
        let mut f = open_streaming(&file).unwrap();
        f.write_all(b"new").unwrap();
        drop(f);
        assert_eq!(std::fs::read(&file).unwrap(), b"new");
        let link = dir.join("link.csv");
        std::os::unix::fs::symlink(&file, &link).unwrap();
        assert!(open_streaming(&link).is_err());
        assert_eq!(std::fs::read(&file).unwrap(), b"new");
        assert!(open_streaming(Path::new("/dev/null")).is_err());
    }

    #[cfg(unix)]
    #[test]
    fn a_named_pipe_is_written_into() {
        let dir = fresh("pipe");
        let pipe = dir.join("pipe");
        let made = std::process::Command::new("mkfifo").arg(&pipe).status();
        if !made.is_ok_and(|s| s.success()) {
            eprintln!("no mkfifo here: skipped");
            return;
        }
        let reader = {
            let pipe = pipe.clone();
            std::thread::spawn(move || std::fs::read(&pipe).unwrap())
        };
        write(&pipe, b"streamed").unwrap();
        assert_eq!(reader.join().unwrap(), b"streamed");
        assert!(is_fifo(
            &std::fs::symlink_metadata(&pipe).unwrap().file_type()
        ));
        assert!(no_part(&dir));
    }
}
