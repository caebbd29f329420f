//! The one way the library reads a user's file: hand description files, URDFs,
//! scenario and task files all come through [`read_text`].
//!
//! A path in a file can name anything: `/dev/zero` (endless), a FIFO (blocks until a
//! writer appears), a directory, or a huge file. Each would hang the program or read
//! until memory runs out, so a file must be a regular file, and it is read up to
//! [`MAX_FILE_BYTES`] only, growing the buffer as the bytes arrive (a small file costs
//! a small buffer; the cap is never allocated up front).

use std::io::Read;
use std::path::Path;

use crate::error::{Error, Result};

/// Largest input file read, in bytes: 16 MiB. The public hand URDFs of
/// `../shared/robots` are 5 to 25 kB (meshes are referenced, not inlined) and a
/// scenario or task file a few kB, so 16 MiB is more than 600 times any real input.
/// Reading is instant; parsing is linear, and the slowest parser, urdf-rs, takes about
/// 0.75 s per MB of dense URDF on the project's machine (3.7 s for 5 MB), so a URDF at
/// the cap is refused or loaded within about 12 s, never read without end.
pub const MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;

/// The text of the file `path`, checked to be a regular file of at most
/// [`MAX_FILE_BYTES`] bytes of UTF-8. Errors are [`Error::Io`] naming the file and what
/// is wrong (not found, not a regular file and what it is instead, too large, not
/// UTF-8).
pub fn read_text(path: &Path) -> Result<String> {
    read_text_capped(path, MAX_FILE_BYTES)
}

/// [`read_text`] with a cap of `cap` bytes (for tests of the cap on small files).
pub fn read_text_capped(path: &Path, cap: u64) -> Result<String> {
    let bytes = read_bytes_capped(path, cap)?;
    String::from_utf8(bytes).map_err(|e| Error::Io {
        file: path.to_path_buf(),
        message: format!(
            "is not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ),
    })
}

/// The bytes of the file `path` (a binary input such as an STL mesh), checked to be a
/// regular file of at most `cap` bytes, by the same rules as [`read_text`]. Errors are
/// [`Error::Io`] naming the file and what is wrong.
pub fn read_bytes_capped(path: &Path, cap: u64) -> Result<Vec<u8>> {
    let fail = |message: String| Error::Io {
        file: path.to_path_buf(),
        message,
    };
    // Checked before opening: opening a FIFO for reading blocks until a writer comes.
    let meta = std::fs::metadata(path).map_err(|e| fail(e.to_string()))?;
    if !meta.is_file() {
        return Err(fail(format!(
            "is {}, not a regular file; give the path of a file",
            file_kind(&meta.file_type())
        )));
    }
    let file = std::fs::File::open(path).map_err(|e| fail(e.to_string()))?;
    // Checked again on the open handle: the path may have been swapped in between.
    let meta = file.metadata().map_err(|e| fail(e.to_string()))?;
    if !meta.is_file() {
        return Err(fail(format!(
            "is {}, not a regular file; give the path of a file",
            file_kind(&meta.file_type())
        )));
    }
    let too_large = || {
        fail(format!(
            "is larger than {} bytes ({} MiB), the limit for an input file",
            cap,
            cap as f64 / (1024.0 * 1024.0)
        ))
    };
    if meta.len() > cap {
        return Err(too_large());
    }
    // The size can change while reading (a file still being written): read one byte
    // past the cap to tell "exactly at the cap" from "over it".
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(cap + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| fail(e.to_string()))?;
    if bytes.len() as u64 > cap {
        return Err(too_large());
    }
    Ok(bytes)
}

/// What a non-regular file is, for the error message.
fn file_kind(t: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a directory"
    } else {
        "not a regular file"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("graspwell-fsio-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn reads_a_file_up_to_the_cap_and_refuses_one_byte_more() {
        let d = scratch("cap");
        let p = d.join("a.toml");
        std::fs::write(&p, "0123456789").unwrap();
        assert_eq!(read_text_capped(&p, 10).unwrap(), "0123456789");
        let e = read_text_capped(&p, 9).unwrap_err().to_string();
        assert!(
            e.contains("a.toml") && e.contains("larger than 9 bytes"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn refuses_directories_devices_and_non_utf8() {
        let d = scratch("kinds");
        let e = read_text(&d).unwrap_err().to_string();
        assert!(e.contains("is a directory, not a regular file"), "{e}");
        #[cfg(unix)]
        {
            let e = read_text(Path::new("/dev/zero")).unwrap_err().to_string();
            assert!(
                e.starts_with("/dev/zero") && e.contains("a character device"),
                "{e}"
            );
        }
        let p = d.join("b.urdf");
        std::fs::write(&p, [b'a', 0xff, b'b']).unwrap();
        let e = read_text(&p).unwrap_err().to_string();
        assert!(e.contains("not UTF-8") && e.contains("offset 1"), "{e}");
        let _ = std::fs::remove_dir_all(&d);
    }
}
