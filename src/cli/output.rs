//! Atomic output: a file is written next to its destination and renamed over it, so an
//! interrupted or failed run never leaves a half-written file behind.

use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` atomically (temporary file in the same directory, then rename).
///
/// # Errors
/// The I/O error, with the path in its message.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// [`write_atomic`] of what `fill` writes, through a buffer: for outputs too large to build
/// in memory first.
pub(crate) fn write_atomic_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), String> {
    let dir = parent_dir(path);
    ensure_dir(dir)?;
    let mut builder = tempfile::Builder::new();
    #[cfg(unix)]
    builder.permissions(output_permissions(path));
    let mut tmp = builder
        .tempfile_in(dir)
        .map_err(|e| format!("{}: cannot create a temporary file: {e}", dir.display()))?;
    {
        let mut w = std::io::BufWriter::new(tmp.as_file_mut());
        fill(&mut w)
            .and_then(|()| w.flush())
            .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    }
    tmp.as_file()
        .sync_all()
        .map_err(|e| format!("{}: cannot sync: {e}", path.display()))?;
    tmp.persist(path)
        .map_err(|e| format!("{}: cannot write: {}", path.display(), e.error))?;
    Ok(())
}

/// Checks before a long computation that its outputs can be written into `dir`: creates
/// the folder if needed and makes (and removes) a temporary file in it, so that a run does
/// not simulate for minutes to fail at its first write.
pub(crate) fn check_writable_dir(dir: &Path) -> Result<(), String> {
    ensure_dir(dir)?;
    tempfile::Builder::new()
        .tempfile_in(dir)
        .map(drop)
        .map_err(|e| format!("{}: cannot write into it: {e}", dir.display()))
}

/// Creates `dir` and its parents if needed; a file in its place is an error.
fn ensure_dir(dir: &Path) -> Result<(), String> {
    if dir.is_file() {
        return Err(format!("{}: is a file, not a folder", dir.display()));
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("{}: cannot create directory: {e}", dir.display()))
}

/// The folder that `path` (a file to be written) will be written into.
pub(crate) fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// The permissions of what replaces `path`: those of the file it replaces (`spinal fmt`
/// must not make a shared source file private), else read-write for the owner and readable
/// by everyone, as a file made by `>` with the usual umask (a temporary file alone would be
/// owner-only).
#[cfg(unix)]
fn output_permissions(path: &Path) -> std::fs::Permissions {
    use std::os::unix::fs::PermissionsExt as _;
    std::fs::metadata(path).map_or_else(
        |_| std::fs::Permissions::from_mode(0o644),
        |m| m.permissions(),
    )
}

/// Writes `text` to `path` atomically, or to stdout when there is no path; returns the exit
/// code (0, or 1 with the error on stderr).
pub(crate) fn emit(path: Option<&Path>, text: &str) -> u8 {
    match path {
        Some(path) => match write_atomic(path, text.as_bytes()) {
            Ok(()) => 0,
            Err(e) => {
                eprintln!("{e}");
                1
            }
        },
        None => print_stdout(text),
    }
}

/// Writes `text` to stdout; returns the exit code. A reader that stops early (`spinal diff A
/// B | head`) closes the pipe: what it did not read is not wanted, so that ends quietly with
/// 0 instead of the panic of `print!`.
pub(crate) fn print_stdout(text: &str) -> u8 {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => 0,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => 0,
        Err(e) => {
            eprintln!("error: cannot write to stdout: {e}");
            1
        }
    }
}
