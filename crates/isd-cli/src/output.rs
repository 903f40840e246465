//! Files the commands write, so that no file a user owns is lost or replaced
//! by accident: every regular file is written into a uniquely named
//! temporary beside it (created exclusively) and renamed over the target only
//! when complete; a device or FIFO named as output is written into, never
//! replaced; an output that is one of the inputs is refused, whatever its
//! spelling (`./spec.json`, a symbolic or a hard link). A temporary holds a
//! lock while its writer lives, so one left by a killed run is told from a
//! running one's and removed; a report folder is locked while its files are
//! renamed in, so concurrent reports never mix.

use crate::Failure;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, LazyLock, Once};
use std::time::SystemTime;

/// The last of SIGINT, SIGTERM or SIGHUP caught while a file is written (0: none).
static SIGNAL: LazyLock<Arc<AtomicUsize>> = LazyLock::new(|| Arc::new(AtomicUsize::new(0)));

/// `true` outside a write: a signal then has its default effect.
static RELEASED: LazyLock<Arc<AtomicBool>> = LazyLock::new(|| Arc::new(AtomicBool::new(true)));

/// `true` once a caught signal has been turned into a [`Failure`], which
/// exits 128 + its number; a signal caught but not reported is raised again
/// when the write ends, so none is swallowed.
static REPORTED: AtomicBool = AtomicBool::new(false);

/// When this process started writing anything: temporaries modified before
/// it and unlocked were left by a run that was killed.
static STARTED: LazyLock<SystemTime> = LazyLock::new(SystemTime::now);

/// Notes the process's start, for telling stale temporaries from those a
/// concurrent run is writing (call first thing).
pub fn started() {
    LazyLock::force(&STARTED);
}

/// While a file is written: SIGINT, SIGTERM and SIGHUP stop the write at
/// its next write or check of [`interrupted`], instead of killing the
/// command, so that its temporary is removed. Dropped, the signals kill the
/// command again, as by default (the computation after a write is not
/// left to run on).
struct Catching;

fn catch_signals() -> Catching {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        for signal in [SIGINT, SIGTERM, SIGHUP] {
            // A failed registration leaves the default: the process dies and
            // its temporary is orphaned, but no user file is touched.
            let _ = signal_hook::flag::register_usize(signal, Arc::clone(&SIGNAL), signal as usize);
            let _ = signal_hook::flag::register_conditional_default(signal, Arc::clone(&RELEASED));
        }
    });
    RELEASED.store(false, Ordering::SeqCst);
    Catching
}

impl Drop for Catching {
    fn drop(&mut self) {
        RELEASED.store(true, Ordering::SeqCst);
        // Caught after the write's last check (during the final sync or
        // rename): the default effect now, as if it had come a moment later.
        if let Some(signal) = interrupted().filter(|_| !REPORTED.load(Ordering::SeqCst)) {
            // SAFETY: raising a signal of ours; its handler is the default's
            // emulation now that RELEASED is set.
            unsafe {
                libc::raise(signal);
            }
        }
    }
}

/// The failure for a caught signal, `what` saying what was left unwritten.
fn signalled(what: impl FnOnce() -> String) -> Option<Failure> {
    let signal = interrupted()?;
    REPORTED.store(true, Ordering::SeqCst);
    Some(Failure {
        status: 128 + signal as u8,
        message: format!("interrupted by {}: {}", signal_name(signal), what()),
    })
}

/// A writer that fails with [`interruption`] once a signal has been caught.
struct Interruptible<W>(W);

impl<W: Write> Write for Interruptible<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match interrupted() {
            Some(_) => Err(interruption()),
            None => self.0.write(buf),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match interrupted() {
            Some(_) => Err(interruption()),
            None => self.0.flush(),
        }
    }
}

/// A file written front to back whose data is sent to the disk as it is
/// written, a chunk at a time, not all at the sync before the rename: the
/// disk then works while the rest is computed, and the final sync waits
/// only for the last chunk (Linux `sync_file_range`, which starts the
/// write-back without waiting for it; elsewhere a plain writer).
struct WriteBehind<'f> {
    file: &'f std::fs::File,
    /// Bytes written so far, and where the last chunk sent to disk ended.
    written: u64,
    sent: u64,
}

impl<'f> WriteBehind<'f> {
    /// The chunk handed to the disk at a time.
    const CHUNK: u64 = 8 << 20;

    fn new(file: &'f std::fs::File) -> Self {
        Self {
            file,
            written: 0,
            sent: 0,
        }
    }

    #[cfg(target_os = "linux")]
    fn send(&mut self) {
        use std::os::fd::AsRawFd;
        if self.written - self.sent >= Self::CHUNK {
            let (from, len) = (self.sent, self.written - self.sent);
            // SAFETY: a plain system call on an open descriptor of ours; it
            // reads no memory of this process. Only a hint: its failure
            // leaves the write-back to the final sync, which reports errors.
            unsafe {
                libc::sync_file_range(
                    self.file.as_raw_fd(),
                    from as libc::off64_t,
                    len as libc::off64_t,
                    libc::SYNC_FILE_RANGE_WRITE,
                );
            }
            self.sent = self.written;
        }
    }

    #[cfg(not(target_os = "linux"))]
    fn send(&mut self) {}
}

impl Write for WriteBehind<'_> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = self.file.write(buf)?;
        self.written += n as u64;
        self.send();
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.file.flush()
    }
}

/// The signal that asked the command to stop, if any.
pub fn interrupted() -> Option<i32> {
    match SIGNAL.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s as i32),
    }
}

/// An error that stops a write because a signal arrived (not of kind
/// `Interrupted`, which `write_all` would retry forever).
pub fn interruption() -> io::Error {
    io::Error::other("interrupted by a signal")
}

fn signal_name(signal: i32) -> &'static str {
    match signal {
        signal_hook::consts::SIGINT => "SIGINT",
        signal_hook::consts::SIGTERM => "SIGTERM",
        signal_hook::consts::SIGHUP => "SIGHUP",
        _ => "a signal",
    }
}

/// How an output path is written.
#[derive(Debug)]
enum Sink {
    /// A device, FIFO or socket: opened and written into, never replaced.
    Special,
    /// A regular file (or none yet): a temporary in `dir` renamed to `target`.
    Replace { target: PathBuf, dir: PathBuf },
}

/// An output file checked before anything is computed.
#[derive(Debug)]
pub struct OutputFile {
    /// The path as the user gave it (for messages).
    path: PathBuf,
    sink: Sink,
}

fn io_failure(path: &Path, e: io::Error) -> Failure {
    Failure {
        status: 1,
        message: format!("{}: {e}", path.display()),
    }
}

/// `Err` when `out` is the same file as one of `inputs` (by identity, not
/// spelling: device and inode, links followed). Nothing is opened: opening
/// a named pipe to compare it would wait for a writer that never comes.
pub fn refuse_input(out: &Path, inputs: &[&Path], flag: &str) -> Result<(), Failure> {
    use std::os::unix::fs::MetadataExt;
    let identity = |p: &Path| std::fs::metadata(p).ok().map(|m| (m.dev(), m.ino()));
    let Some(target) = identity(out) else {
        return Ok(());
    };
    for input in inputs {
        if identity(input) == Some(target) {
            return Err(Failure {
                status: 2,
                message: format!(
                    "{flag}: {} is the input {}: writing it would replace the input; choose another path",
                    out.display(),
                    input.display()
                ),
            });
        }
    }
    Ok(())
}

impl OutputFile {
    /// Checks `path` as the output named by `flag`: not a folder, not one of
    /// `inputs`, and where a symbolic link points (its target is replaced, as
    /// `>` in a shell writes through it).
    pub fn new(path: &Path, inputs: &[&Path], flag: &str) -> Result<Self, Failure> {
        let usage = |message: String| Failure { status: 2, message };
        refuse_input(path, inputs, flag)?;
        if path.as_os_str().as_encoded_bytes().ends_with(b"/") && !path.is_dir() {
            return Err(usage(format!(
                "{flag}: {} ends in / but is no folder: name a file",
                path.display()
            )));
        }
        let sink = match std::fs::metadata(path) {
            Ok(m) if m.is_dir() => {
                return Err(usage(format!("{flag}: {} is a folder", path.display())));
            }
            Ok(m) if !m.is_file() => Sink::Special,
            Ok(_) => {
                let target = std::fs::canonicalize(path).map_err(|e| io_failure(path, e))?;
                let dir = target.parent().map(Path::to_path_buf).unwrap_or_default();
                Sink::Replace { target, dir }
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                if std::fs::symlink_metadata(path).is_ok() {
                    return Err(usage(format!(
                        "{flag}: {} is a symbolic link to a missing file",
                        path.display()
                    )));
                }
                let name = path
                    .file_name()
                    .ok_or_else(|| usage(format!("{flag}: {} names no file", path.display())))?;
                let parent = match path.parent() {
                    Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
                    _ => PathBuf::from("."),
                };
                let dir = std::fs::canonicalize(&parent).map_err(|e| io_failure(&parent, e))?;
                Sink::Replace {
                    target: dir.join(name),
                    dir,
                }
            }
            Err(e) => return Err(io_failure(path, e)),
        };
        Ok(Self {
            path: path.to_path_buf(),
            sink,
        })
    }

    /// Bytes free for this output on its file system, where that can be told
    /// (`None` for a device or FIFO, which is written straight).
    pub fn free_space(&self) -> Option<u64> {
        match &self.sink {
            Sink::Special => None,
            Sink::Replace { dir, .. } => rustix::fs::statvfs(dir.as_path())
                .ok()
                .map(|s| s.f_bavail.saturating_mul(s.f_frsize)),
        }
    }

    /// Writes the file with `fill`: complete and renamed into place, or not
    /// at all (the temporary removed). A signal while it is written stops
    /// it (every write fails from then on, and nothing is renamed) and the
    /// command exits 128 + its number. A device or FIFO has no temporary to
    /// remove: signals keep their default effect there, so a FIFO that no
    /// reader opens, or one that stops reading, never holds the command.
    pub fn write<T>(
        &self,
        fill: impl FnOnce(&mut dyn Write) -> io::Result<T>,
    ) -> Result<T, Failure> {
        let fail = |e: io::Error| self.failure(e);
        match &self.sink {
            Sink::Special => {
                let file = std::fs::OpenOptions::new()
                    .write(true)
                    .open(&self.path)
                    .map_err(fail)?;
                let mut w = io::BufWriter::with_capacity(1 << 16, Interruptible(file));
                let out = fill(&mut w).map_err(fail)?;
                w.flush().map_err(fail)?;
                Ok(out)
            }
            Sink::Replace { target, dir } => {
                let _catching = catch_signals();
                let temp = Temporary::new(target, dir).map_err(fail)?;
                let mut w = io::BufWriter::with_capacity(
                    1 << 16,
                    Interruptible(WriteBehind::new(temp.file.as_file())),
                );
                let out = fill(&mut w).map_err(fail)?;
                w.flush().map_err(fail)?;
                drop(w);
                temp.sync().map_err(fail)?;
                if interrupted().is_some() {
                    return Err(fail(interruption()));
                }
                temp.rename().map_err(fail)?;
                Ok(out)
            }
        }
    }

    fn failure(&self, e: io::Error) -> Failure {
        signalled(|| format!("{} was not written", self.path.display()))
            .unwrap_or_else(|| io_failure(&self.path, e))
    }
}

/// A complete file's content waiting in a temporary beside its target.
struct Temporary {
    file: tempfile::NamedTempFile,
    target: PathBuf,
}

/// The random part of a temporary's name (tempfile's default length).
const RANDOM: usize = 6;

impl Temporary {
    /// An empty temporary `.NAME.XXXXXX.partial` in `dir`, created exclusively
    /// and locked while it lives; first removes those of the same target
    /// that an earlier run left (see [`Temporary::stale`]).
    fn new(target: &Path, dir: &Path) -> io::Result<Self> {
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        // Keep the prefix short: the temporary's name must fit where the target's does.
        let prefix = format!(".{}.", name.chars().take(32).collect::<String>());
        Self::stale(dir, &prefix);
        let file = tempfile::Builder::new()
            .prefix(&prefix)
            .suffix(".partial")
            .rand_bytes(RANDOM)
            .tempfile_in(dir)?;
        // A lock no other process holds (the file is new); failing, the
        // temporary is only at risk from a cleaner started after it was
        // modified last, which skips it.
        let _ = rustix::fs::flock(
            file.as_file(),
            rustix::fs::FlockOperation::NonBlockingLockExclusive,
        );
        Ok(Self {
            file,
            target: target.to_path_buf(),
        })
    }

    /// Removes this process's owner's temporaries `PREFIX` + 6 ASCII letters
    /// or digits + `.partial` in `dir` that no live writer holds: regular files, not
    /// modified since this process started, whose lock is free (a killed
    /// run's, whose lock died with it). Each removal is said on stderr.
    fn stale(dir: &Path, prefix: &str) {
        use std::os::unix::fs::MetadataExt;
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        let owner = rustix::process::geteuid().as_raw();
        for entry in entries.flatten() {
            let name = entry.file_name();
            let Some(middle) = name
                .to_str()
                .and_then(|n| n.strip_prefix(prefix))
                .and_then(|n| n.strip_suffix(".partial"))
            else {
                continue;
            };
            let path = entry.path();
            // tempfile's random part: ASCII letters and digits only
            let stale = middle.len() == RANDOM
                && middle.bytes().all(|b| b.is_ascii_alphanumeric())
                && std::fs::symlink_metadata(&path).is_ok_and(|m| {
                    m.is_file() && m.uid() == owner && m.modified().is_ok_and(|t| t < *STARTED)
                });
            let free = || {
                std::fs::File::open(&path).is_ok_and(|f| {
                    rustix::fs::flock(&f, rustix::fs::FlockOperation::NonBlockingLockExclusive)
                        .is_ok()
                })
            };
            if stale && free() && std::fs::remove_file(&path).is_ok() {
                crate::warn(&format!(
                    "removed {}, a temporary an earlier run left when it was killed",
                    path.display()
                ));
            }
        }
    }

    /// Flushes to disk and gives the usual permissions (the replaced file's,
    /// or rw-r--r--).
    fn sync(&self) -> io::Result<()> {
        let file = self.file.as_file();
        file.sync_all()?;
        let permissions = match std::fs::metadata(&self.target) {
            Ok(m) => m.permissions(),
            Err(_) => {
                use std::os::unix::fs::PermissionsExt;
                std::fs::Permissions::from_mode(0o644)
            }
        };
        file.set_permissions(permissions)
    }

    /// Renames over the target (after [`Temporary::sync`]).
    fn rename(self) -> io::Result<()> {
        self.file.persist(&self.target).map_err(|e| e.error)?;
        Ok(())
    }
}

/// An exclusive lock on a report folder, held while its files are written
/// and renamed in: a concurrent report into the same folder waits, so the
/// folder ends as one run's whole output. Waiting, signals still stop it.
struct FolderLock {
    _folder: std::fs::File,
}

impl FolderLock {
    fn take(dir: &Path, flag: &str) -> Result<Self, Failure> {
        let folder = std::fs::File::open(dir).map_err(|e| io_failure(dir, e))?;
        let mut said = false;
        loop {
            match rustix::fs::flock(
                &folder,
                rustix::fs::FlockOperation::NonBlockingLockExclusive,
            ) {
                Ok(()) => return Ok(Self { _folder: folder }),
                Err(rustix::io::Errno::WOULDBLOCK) => {}
                Err(e) => return Err(io_failure(dir, e.into())),
            }
            if let Some(f) = signalled(|| format!("nothing was written to {}", dir.display())) {
                return Err(f);
            }
            if !said {
                crate::warn(&format!(
                    "{flag}: another run is writing to {}; waiting for it to finish",
                    dir.display()
                ));
                said = true;
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
    }
}

/// Writes several files into `dir` (created if missing) as one step: every
/// file is first written whole to its temporary, and only then are they all
/// renamed into place, so a full disk or a signal leaves the previous files
/// as they were. No file may be one of `inputs`.
pub fn write_files(
    dir: &Path,
    files: &[(String, String)],
    inputs: &[&Path],
    flag: &str,
) -> Result<(), Failure> {
    let usage = |message: String| Failure { status: 2, message };
    let _catching = catch_signals();
    // `regfile/` is checked as `regfile` (the OS would say "File exists")
    let spelled = dir.as_os_str().as_encoded_bytes();
    let bare = match spelled.iter().rposition(|&b| b != b'/') {
        Some(end) if end + 1 < spelled.len() => Path::new(
            std::str::from_utf8(&spelled[..=end]).map_or(dir.as_os_str(), std::ffi::OsStr::new),
        ),
        _ => dir,
    };
    match (std::fs::metadata(bare), std::fs::symlink_metadata(bare)) {
        (Ok(m), _) if !m.is_dir() => {
            return Err(usage(format!(
                "{flag}: {} is a file, not a folder: a report is a folder of files; name a folder (it is created if missing)",
                dir.display()
            )));
        }
        (Err(e), Ok(_)) if e.kind() == io::ErrorKind::NotFound => {
            return Err(usage(format!(
                "{flag}: {} is a symbolic link to a missing folder",
                dir.display()
            )));
        }
        _ => {}
    }
    std::fs::create_dir_all(dir).map_err(|e| io_failure(dir, e))?;
    let real = std::fs::canonicalize(dir).map_err(|e| io_failure(dir, e))?;
    let _lock = FolderLock::take(&real, flag)?;
    let mut temps = Vec::with_capacity(files.len());
    for (name, _) in files {
        let target = dir.join(name);
        refuse_input(&target, inputs, flag)?;
        if let Ok(m) = std::fs::symlink_metadata(&target) {
            let kind = if m.is_dir() {
                "a folder"
            } else if m.is_symlink() {
                "a symbolic link"
            } else if !m.is_file() {
                "a FIFO, device or socket"
            } else {
                continue;
            };
            return Err(usage(format!(
                "{flag}: {} is {kind}: a report's files are written whole and renamed into place, \
                 which would replace it; move it away or choose another folder",
                target.display()
            )));
        }
    }
    // A signal before the last temporary is complete and synced: nothing
    // is renamed.
    let stopped = || signalled(|| format!("nothing was written to {}", dir.display()));
    for (name, text) in files {
        if let Some(f) = stopped() {
            return Err(f);
        }
        let target = real.join(name);
        let fail = |e: io::Error| io_failure(&dir.join(name), e);
        let temp = Temporary::new(&target, &real).map_err(fail)?;
        let mut w = io::BufWriter::new(temp.file.as_file());
        w.write_all(text.as_bytes()).map_err(fail)?;
        w.flush().map_err(fail)?;
        drop(w);
        temp.sync().map_err(fail)?;
        temps.push(temp);
    }
    if let Some(f) = stopped() {
        return Err(f);
    }
    for temp in temps {
        let shown = dir.join(temp.target.file_name().unwrap_or_default());
        temp.rename().map_err(|e| io_failure(&shown, e))?;
    }
    Ok(())
}
