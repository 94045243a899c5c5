//! Reading the files a load names: regular files only (a device, a FIFO or a folder is an
//! error, never an endless read or a wait for a writer), and never more bytes than the load's
//! [`LoadLimits`](super::LoadLimits) allow or the reference declares.

use std::io::Read;
use std::path::Path;

use super::limits::{Budget, Overrun};

/// Why a file could not be read.
#[derive(Debug)]
pub(crate) enum FileError {
    /// The operating system's reason (not found, permission denied).
    Io(std::io::Error),
    /// It is not a regular file: what it is instead ("a character device").
    NotRegular(&'static str),
    /// It is larger than a limit allows.
    Limit(Overrun),
}

impl FileError {
    /// The reason, naming `path`.
    pub fn reason(&self, path: &Path) -> String {
        match self {
            FileError::Io(e) => format!("cannot read {}: {e}", path.display()),
            FileError::NotRegular(kind) => format!("{} is {kind}, not a regular file", path.display()),
            FileError::Limit(over) => over.to_string(),
        }
    }
}

impl From<Overrun> for FileError {
    fn from(over: Overrun) -> Self {
        FileError::Limit(over)
    }
}

/// The whole of the regular file `path`, charged to `budget`.
pub(crate) fn read(path: &Path, budget: &mut Budget) -> Result<Vec<u8>, FileError> {
    read_up_to(path, None, budget)
}

/// The first `declared` bytes of the regular file `path` (fewer when it is shorter: the caller
/// says whether that is an error); the rest is never read. `declared` must fit the file limit.
pub(crate) fn read_prefix(path: &Path, declared: u64, budget: &mut Budget) -> Result<Vec<u8>, FileError> {
    read_up_to(path, Some(declared), budget)
}

fn read_up_to(path: &Path, declared: Option<u64>, budget: &mut Budget) -> Result<Vec<u8>, FileError> {
    let file = open_regular(path)?;
    let length = file.metadata().map_err(FileError::Io)?.len();
    let name = || format!("{} ({} bytes)", path.display(), declared.unwrap_or(length));
    budget.file(name, declared.unwrap_or(length))?;
    let expected = declared.map_or(length, |d| d.min(length));
    budget.read(name, expected)?;
    // A file that grows while read (or reports no size: /proc) is cut one byte past the limit.
    let cap = declared.unwrap_or_else(|| budget.limits().file_bytes.saturating_add(1));
    let mut bytes = Vec::with_capacity(usize::try_from(expected).unwrap_or(0));
    file.take(cap).read_to_end(&mut bytes).map_err(FileError::Io)?;
    let read = bytes.len() as u64;
    if read > expected {
        budget.file(|| format!("{} (more than {expected} bytes as read)", path.display()), read)?;
        budget.read(|| format!("{} (more than {expected} bytes as read)", path.display()), read - expected)?;
    }
    Ok(bytes)
}

/// `path` opened for reading when it is a regular file (after symbolic links).
fn open_regular(path: &Path) -> Result<std::fs::File, FileError> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    // A FIFO opens at once instead of waiting for a writer (then fails the check below); the
    // flag changes nothing for regular files.
    #[cfg(unix)]
    std::os::unix::fs::OpenOptionsExt::custom_flags(&mut options, libc::O_NONBLOCK);
    let file = options.open(path).map_err(FileError::Io)?;
    let kind = file.metadata().map_err(FileError::Io)?.file_type();
    if kind.is_file() { Ok(file) } else { Err(FileError::NotRegular(describe(kind))) }
}

fn describe(kind: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_char_device() {
            return "a character device";
        }
        if kind.is_block_device() {
            return "a block device";
        }
        if kind.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if kind.is_socket() {
            return "a socket";
        }
    }
    if kind.is_dir() { "a folder" } else { "not a file" }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::asset::LoadLimits;

    fn scratch(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("lucerna-file-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn regular_files_are_read_within_their_limits() {
        let dir = scratch("limits");
        let path = dir.join("a.bin");
        std::fs::write(&path, [7u8; 100]).unwrap();
        let mut budget = Budget::new(&LoadLimits { file_bytes: 100, read_bytes: 150, ..Default::default() });
        assert_eq!(read(&path, &mut budget).unwrap().len(), 100);
        assert_eq!(read_prefix(&path, 40, &mut budget).unwrap().len(), 40, "a prefix reads no further");
        let over = read(&path, &mut budget).unwrap_err();
        assert!(over.reason(&path).contains("LoadLimits::read_bytes"), "{}", over.reason(&path));
        let mut budget = Budget::new(&LoadLimits { file_bytes: 99, ..Default::default() });
        assert!(read(&path, &mut budget).unwrap_err().reason(&path).contains("LoadLimits::file_bytes = 99 bytes"));
        assert!(matches!(read_prefix(&path, 1000, &mut budget), Err(FileError::Limit(o)) if o.value == 1000), "declared sizes are limited");
        assert_eq!(read_prefix(&path, 50, &mut budget).unwrap().len(), 50);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    #[cfg(unix)]
    fn devices_fifos_and_folders_are_refused_at_once() {
        let dir = scratch("kinds");
        let mut budget = Budget::new(&LoadLimits::default());
        let reason = |p: &Path, budget: &mut Budget| read(p, budget).unwrap_err().reason(p);
        assert_eq!(reason(Path::new("/dev/zero"), &mut budget), "/dev/zero is a character device, not a regular file");
        std::os::unix::fs::symlink("/dev/zero", dir.join("zero.bin")).unwrap();
        assert!(reason(&dir.join("zero.bin"), &mut budget).ends_with("zero.bin is a character device, not a regular file"));
        let fifo = dir.join("fifo");
        let c = std::ffi::CString::new(fifo.to_string_lossy().as_bytes()).unwrap();
        // SAFETY: a valid NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        assert!(reason(&fifo, &mut budget).ends_with("is a FIFO (named pipe), not a regular file"), "no wait for a writer");
        assert!(reason(&dir, &mut budget).ends_with("is a folder, not a regular file"));
        assert!(
            reason(&dir.join("none"), &mut budget).contains("cannot read")
                && reason(&dir.join("none"), &mut budget).contains("No such file")
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_huge_sparse_file_reads_only_its_declared_prefix() {
        let dir = scratch("sparse");
        let path = dir.join("big.bin");
        let file = std::fs::File::create(&path).unwrap();
        file.set_len(100 << 30).unwrap(); // 100 GiB of holes: no disk used
        let mut budget = Budget::new(&LoadLimits::default());
        assert_eq!(read_prefix(&path, 44, &mut budget).unwrap(), vec![0; 44]);
        assert!(read(&path, &mut budget).unwrap_err().reason(&path).contains("LoadLimits::file_bytes"), "refused by its size, unread");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
