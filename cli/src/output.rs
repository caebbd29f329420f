//! Every file the CLI writes (`plan --out` and its best-so-far snapshots, `sweep --csv`
//! and `--plot`) and stdout itself, and the backstop that no non-finite number reaches
//! any of them.
//!
//! An output path is checked with [`prepare`] before any computation, so a typo in it
//! costs nothing: the directory must exist and take a new file, the target must not be a
//! directory, nor one of the run's inputs (writing the result over the task file would
//! destroy it). A symlink is followed and its target written, so the link stays a link.
//! A regular file (or a new one) is replaced atomically: the text goes to a temporary
//! file with a unique name in the target's directory, which is renamed over the target,
//! so a reader (or a second run writing the same path) sees the old file or the new one,
//! never half of one; on every failure the temporary file is removed. A target that is
//! not a regular file (`/dev/null`, a FIFO) is written directly: replacing a device node
//! by a file would break it for everyone.

use std::fs;
use std::io::{ErrorKind, Write as _};
use std::path::{Path, PathBuf};

use graspwell::error::{Error, Result};

/// An output file checked by [`prepare`], ready to be written (as often as needed).
#[derive(Debug, Clone)]
pub(crate) struct Output {
    /// The option that names it, for messages: `--out`, `--csv`, `--plot`.
    option: &'static str,
    /// The path as given on the command line, for messages.
    given: PathBuf,
    /// The file written: symlinks resolved, absolute.
    target: PathBuf,
    /// The target exists and is not a regular file (a device, a FIFO): written directly.
    special: bool,
}

/// Most symlinks followed from an output path (Linux's own limit, ELOOP beyond it).
const MAX_SYMLINKS: usize = 40;

/// Check that `path` (named by `option`) can be written, before any computation: its
/// directory exists and takes a new file, it is not a directory, and it is none of
/// `inputs` (the run's input files: compared after resolving symlinks on both sides).
pub(crate) fn prepare(option: &'static str, path: &Path, inputs: &[&Path]) -> Result<Output> {
    let refuse = |message: String| Error::Output {
        option: option.into(),
        file: path.to_path_buf(),
        message,
    };
    if path.as_os_str().is_empty() {
        return Err(refuse("empty path".into()));
    }
    // "out/" names a directory, even one that does not exist yet.
    if path.as_os_str().to_string_lossy().ends_with('/') {
        return Err(refuse("names a directory, not a file".into()));
    }
    let target = resolve(path).map_err(refuse)?;
    let special = match fs::metadata(&target) {
        Ok(m) if m.is_dir() => return Err(refuse("is a directory, not a file".into())),
        Ok(m) => !m.is_file(),
        Err(e) if e.kind() == ErrorKind::NotFound => false,
        Err(e) => return Err(refuse(format!("cannot inspect {}: {e}", target.display()))),
    };
    for input in inputs {
        if fs::canonicalize(input).is_ok_and(|p| p == target) {
            return Err(refuse(format!(
                "is an input of this run ({}); writing the result there would destroy it",
                input.display()
            )));
        }
    }
    let out = Output {
        option,
        given: path.to_path_buf(),
        target,
        special,
    };
    if out.special {
        // Opening a FIFO for writing waits for a reader: leave that to the write.
        if !is_fifo(&out.target) {
            fs::OpenOptions::new()
                .write(true)
                .open(&out.target)
                .map_err(|e| refuse(format!("cannot open for writing: {e}")))?;
        }
    } else {
        // The same kind of temporary file the write makes, removed when dropped: proves
        // that the directory exists, is writable and has room for a file.
        out.temporary().map_err(|e| {
            refuse(format!(
                "cannot create a file in {}: {e}",
                out.dir().display()
            ))
        })?;
    }
    Ok(out)
}

/// Two options naming the same file would have one overwrite the other.
pub(crate) fn distinct(a: &Output, b: &Output) -> Result<()> {
    if a.target == b.target {
        return Err(Error::Output {
            option: b.option.into(),
            file: b.given.clone(),
            message: format!("is the same file as {} {}", a.option, a.given.display()),
        });
    }
    Ok(())
}

impl Output {
    /// The path as given on the command line.
    pub(crate) fn path(&self) -> &Path {
        &self.given
    }

    /// Replace the file's contents with `bytes` (see the module docs for how). A failure
    /// here, after [`prepare`] succeeded, is the environment's (a full disk, a directory
    /// removed meanwhile): [`Error::Environment`].
    pub(crate) fn write(&self, bytes: &[u8]) -> Result<()> {
        let fail = |e: std::io::Error| {
            Error::Environment(format!(
                "{} {}: cannot write: {e}",
                self.option,
                self.given.display()
            ))
        };
        if self.special {
            let mut f = fs::OpenOptions::new()
                .write(true)
                .open(&self.target)
                .map_err(fail)?;
            return f.write_all(bytes).and_then(|()| f.flush()).map_err(fail);
        }
        let mut tmp = self.temporary().map_err(fail)?;
        // An existing file keeps its permissions; a new one gets the umask's (set by
        // `temporary`). Dropping `tmp` on any error below removes it.
        if let Ok(m) = fs::metadata(&self.target) {
            tmp.as_file()
                .set_permissions(m.permissions())
                .map_err(fail)?;
        }
        tmp.write_all(bytes)
            .and_then(|()| tmp.flush())
            .map_err(fail)?;
        // On failure the error owns the temporary file, and dropping it removes it.
        tmp.persist(&self.target).map_err(|e| fail(e.error))?;
        Ok(())
    }

    fn dir(&self) -> &Path {
        self.target.parent().unwrap_or(Path::new("/"))
    }

    /// A new, uniquely named temporary file beside the target: `.NAME.XXXXXX.tmp`, hidden
    /// and recognisably ours should a crash leave it behind.
    fn temporary(&self) -> std::io::Result<tempfile::NamedTempFile> {
        let name = self
            .target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let prefix = format!(".{name}.");
        let mut b = tempfile::Builder::new();
        b.prefix(&prefix).suffix(".tmp");
        // What a plain create would give (tempfile's default is 0600): 0666 less umask.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt as _;
            b.permissions(fs::Permissions::from_mode(0o666));
        }
        b.tempfile_in(self.dir())
    }
}

/// The file `path` names once every symlink is followed (absolute). A path that does
/// not exist yet (or a dangling symlink's target) resolves through its directory, which
/// must exist.
fn resolve(path: &Path) -> std::result::Result<PathBuf, String> {
    let mut p = path.to_path_buf();
    for _ in 0..=MAX_SYMLINKS {
        match fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = fs::read_link(&p)
                    .map_err(|e| format!("cannot read the symlink {}: {e}", p.display()))?;
                p = match p.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            Ok(_) => {
                return fs::canonicalize(&p)
                    .map_err(|e| format!("cannot resolve {}: {e}", p.display()));
            }
            Err(e) if e.kind() == ErrorKind::NotFound => {
                let Some(name) = p.file_name() else {
                    return Err(format!("{} names no file", p.display()));
                };
                let dir = match p.parent() {
                    Some(d) if !d.as_os_str().is_empty() => d,
                    _ => Path::new("."),
                };
                let dir = fs::canonicalize(dir)
                    .map_err(|e| format!("no directory {}: {e}", dir.display()))?;
                if !dir.is_dir() {
                    return Err(format!("{} is not a directory", dir.display()));
                }
                return Ok(dir.join(name));
            }
            Err(e) => return Err(format!("cannot inspect {}: {e}", p.display())),
        }
    }
    Err(format!("more than {MAX_SYMLINKS} levels of symlinks"))
}

fn is_fifo(path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        fs::metadata(path).is_ok_and(|m| m.file_type().is_fifo())
    }
    #[cfg(not(unix))]
    {
        let _ = path;
        false
    }
}

/// Write to stdout. A closed pipe (EPIPE: the reader of `graspwell ... | head` left) or a
/// full device (`/dev/full`) is the environment's doing, reported as such (exit code 4).
pub(crate) fn write_stdout(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| {
            let why = match e.kind() {
                ErrorKind::BrokenPipe => "stdout was closed (the reading end of the pipe left)",
                ErrorKind::StorageFull => "stdout is full (no space left on the device)",
                _ => "the write failed",
            };
            Error::Environment(format!("cannot write the result to stdout: {why}: {e}"))
        })
}

/// A line on stderr (a note, a warning, an error). `eprintln!` would panic on a stderr
/// that refuses it (`2>/dev/full`); there is nowhere left to report that, so it is
/// dropped and the exit code still tells.
pub(crate) fn note(line: std::fmt::Arguments) {
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}

/// The backstop behind input validation: every number in `value` (as it would be
/// serialised, so the same walk covers the tables, built from the same data, and the
/// JSON) must be finite. The first that is not becomes [`Error::NonFinite`], naming its
/// field (`best.directions[2].alpha_max`) and `input`, the run's input file(s); it is
/// never printed (serde_json would print NaN as `null`, a table as `NaN`).
pub(crate) fn check_finite<T: serde::Serialize + ?Sized>(value: &T, input: &str) -> Result<()> {
    let mut path = Vec::new();
    match value.serialize(Finite { path: &mut path }) {
        Ok(()) => Ok(()),
        Err(NotFinite::At { field, value }) => Err(Error::NonFinite {
            input: input.into(),
            field,
            value,
        }),
        // Only a hand-written Serialize impl can fail on its own; none of ours do.
        Err(NotFinite::Other(m)) => Err(Error::Internal(format!(
            "cannot check the output of {input}: {m}"
        ))),
    }
}

/// Why [`Finite`] stopped.
#[derive(Debug)]
enum NotFinite {
    At { field: String, value: f64 },
    Other(String),
}

impl std::fmt::Display for NotFinite {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NotFinite::At { field, value } => write!(f, "{field} = {value}"),
            NotFinite::Other(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for NotFinite {}

impl serde::ser::Error for NotFinite {
    fn custom<M: std::fmt::Display>(msg: M) -> Self {
        NotFinite::Other(msg.to_string())
    }
}

/// A serde serializer that writes nothing: it walks the value, keeping the path to the
/// current field, and fails at the first non-finite float.
struct Finite<'p> {
    path: &'p mut Vec<String>,
}

impl Finite<'_> {
    fn float(self, v: f64) -> std::result::Result<(), NotFinite> {
        if v.is_finite() {
            return Ok(());
        }
        let mut field = String::new();
        for seg in self.path.iter() {
            if !field.is_empty() && !seg.starts_with('[') {
                field.push('.');
            }
            field.push_str(seg);
        }
        if field.is_empty() {
            field.push_str("value");
        }
        Err(NotFinite::At { field, value: v })
    }

    /// Check `value` as the child `seg` of the current field.
    fn child<T: serde::Serialize + ?Sized>(
        path: &mut Vec<String>,
        seg: String,
        value: &T,
    ) -> std::result::Result<(), NotFinite> {
        path.push(seg);
        let r = value.serialize(Finite { path: &mut *path });
        path.pop();
        r
    }
}

/// The compound half of [`Finite`]: a sequence, tuple, map or struct being walked.
struct FiniteCompound<'p> {
    path: &'p mut Vec<String>,
    index: usize,
    /// The current map key, as a field name.
    key: String,
    /// A variant's name was pushed onto `path`: pop it at the end.
    pop: bool,
}

impl FiniteCompound<'_> {
    fn element<T: serde::Serialize + ?Sized>(
        &mut self,
        value: &T,
    ) -> std::result::Result<(), NotFinite> {
        let seg = format!("[{}]", self.index);
        self.index += 1;
        Finite::child(self.path, seg, value)
    }

    fn field<T: serde::Serialize + ?Sized>(
        &mut self,
        name: &str,
        value: &T,
    ) -> std::result::Result<(), NotFinite> {
        Finite::child(self.path, name.to_string(), value)
    }
}

macro_rules! finite_ok {
    ($($name:ident: $t:ty),* $(,)?) => {
        $(fn $name(self, _: $t) -> std::result::Result<(), NotFinite> { Ok(()) })*
    };
}

impl<'p> serde::Serializer for Finite<'p> {
    type Ok = ();
    type Error = NotFinite;
    type SerializeSeq = FiniteCompound<'p>;
    type SerializeTuple = FiniteCompound<'p>;
    type SerializeTupleStruct = FiniteCompound<'p>;
    type SerializeTupleVariant = FiniteCompound<'p>;
    type SerializeMap = FiniteCompound<'p>;
    type SerializeStruct = FiniteCompound<'p>;
    type SerializeStructVariant = FiniteCompound<'p>;

    finite_ok!(
        serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
        serialize_u64: u64, serialize_char: char, serialize_str: &str,
        serialize_bytes: &[u8],
    );

    fn serialize_f32(self, v: f32) -> std::result::Result<(), NotFinite> {
        self.float(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> std::result::Result<(), NotFinite> {
        self.float(v)
    }
    fn serialize_none(self) -> std::result::Result<(), NotFinite> {
        Ok(())
    }
    fn serialize_some<T: serde::Serialize + ?Sized>(
        self,
        value: &T,
    ) -> std::result::Result<(), NotFinite> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> std::result::Result<(), NotFinite> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> std::result::Result<(), NotFinite> {
        Ok(())
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
    ) -> std::result::Result<(), NotFinite> {
        Ok(())
    }
    fn serialize_newtype_struct<T: serde::Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> std::result::Result<(), NotFinite> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: serde::Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> std::result::Result<(), NotFinite> {
        Finite::child(self.path, variant.to_string(), value)
    }
    fn serialize_seq(self, _: Option<usize>) -> std::result::Result<FiniteCompound<'p>, NotFinite> {
        Ok(self.compound())
    }
    fn serialize_tuple(self, _: usize) -> std::result::Result<FiniteCompound<'p>, NotFinite> {
        Ok(self.compound())
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<FiniteCompound<'p>, NotFinite> {
        Ok(self.compound())
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> std::result::Result<FiniteCompound<'p>, NotFinite> {
        self.path.push(variant.to_string());
        Ok(self.compound_popping())
    }
    fn serialize_map(self, _: Option<usize>) -> std::result::Result<FiniteCompound<'p>, NotFinite> {
        Ok(self.compound())
    }
    fn serialize_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<FiniteCompound<'p>, NotFinite> {
        Ok(self.compound())
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> std::result::Result<FiniteCompound<'p>, NotFinite> {
        self.path.push(variant.to_string());
        Ok(self.compound_popping())
    }
}

impl<'p> Finite<'p> {
    fn compound(self) -> FiniteCompound<'p> {
        FiniteCompound {
            path: self.path,
            index: 0,
            key: String::new(),
            pop: false,
        }
    }

    /// A variant's compound: its name was pushed, and `end` pops it.
    fn compound_popping(self) -> FiniteCompound<'p> {
        FiniteCompound {
            path: self.path,
            index: 0,
            key: String::new(),
            pop: true,
        }
    }
}

impl FiniteCompound<'_> {
    fn finish(self) -> std::result::Result<(), NotFinite> {
        if self.pop {
            self.path.pop();
        }
        Ok(())
    }
}

/// The four positional compounds (sequence, tuple, tuple struct, tuple variant) walk
/// their elements alike: serde gives each its own trait, so one macro writes them.
macro_rules! positional_compound {
    ($($trait:ident :: $method:ident),* $(,)?) => {$(
        impl serde::ser::$trait for FiniteCompound<'_> {
            type Ok = ();
            type Error = NotFinite;
            fn $method<T: serde::Serialize + ?Sized>(
                &mut self,
                v: &T,
            ) -> std::result::Result<(), NotFinite> {
                self.element(v)
            }
            fn end(self) -> std::result::Result<(), NotFinite> {
                self.finish()
            }
        }
    )*};
}

positional_compound!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field,
);

impl serde::ser::SerializeMap for FiniteCompound<'_> {
    type Ok = ();
    type Error = NotFinite;
    fn serialize_key<T: serde::Serialize + ?Sized>(
        &mut self,
        k: &T,
    ) -> std::result::Result<(), NotFinite> {
        // Map keys are names in our reports (and the fields of a `serde(flatten)`).
        self.key = match serde_json::to_value(k) {
            Ok(serde_json::Value::String(name)) => name,
            _ => format!("[{}]", self.index),
        };
        self.index += 1;
        Finite::child(self.path, self.key.clone(), k)
    }
    fn serialize_value<T: serde::Serialize + ?Sized>(
        &mut self,
        v: &T,
    ) -> std::result::Result<(), NotFinite> {
        Finite::child(self.path, self.key.clone(), v)
    }
    fn end(self) -> std::result::Result<(), NotFinite> {
        Ok(())
    }
}

impl serde::ser::SerializeStruct for FiniteCompound<'_> {
    type Ok = ();
    type Error = NotFinite;
    fn serialize_field<T: serde::Serialize + ?Sized>(
        &mut self,
        name: &'static str,
        v: &T,
    ) -> std::result::Result<(), NotFinite> {
        self.field(name, v)
    }
    fn end(self) -> std::result::Result<(), NotFinite> {
        self.finish()
    }
}

impl serde::ser::SerializeStructVariant for FiniteCompound<'_> {
    type Ok = ();
    type Error = NotFinite;
    fn serialize_field<T: serde::Serialize + ?Sized>(
        &mut self,
        name: &'static str,
        v: &T,
    ) -> std::result::Result<(), NotFinite> {
        self.field(name, v)
    }
    fn end(self) -> std::result::Result<(), NotFinite> {
        self.finish()
    }
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    /// A fresh, empty directory for one test.
    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!(
            "graspwell-output-unit-{}-{name}",
            std::process::id()
        ));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[derive(serde::Serialize)]
    struct Report {
        name: String,
        best: Option<Best>,
        top: Vec<Best>,
    }

    #[derive(serde::Serialize)]
    struct Best {
        score: f64,
        directions: Vec<[f64; 2]>,
    }

    fn report(x: f64) -> Report {
        Report {
            name: "r".into(),
            best: Some(Best {
                score: 1.5,
                directions: vec![[1.0, 2.0], [3.0, x]],
            }),
            top: vec![],
        }
    }

    #[test]
    fn a_finite_report_passes_the_backstop() {
        check_finite(&report(4.0), "a.toml").unwrap();
    }

    #[test]
    fn a_nan_deep_in_a_report_is_refused_naming_its_field_and_the_input() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            match check_finite(&report(bad), "a.toml, task.toml") {
                Err(Error::NonFinite {
                    input,
                    field,
                    value,
                }) => {
                    assert_eq!(input, "a.toml, task.toml");
                    assert_eq!(field, "best.directions[1][1]");
                    assert_eq!(value.to_bits(), bad.to_bits());
                }
                other => panic!("{bad}: {other:?}"),
            }
        }
        let e = check_finite(&report(f64::NAN), "a.toml").unwrap_err();
        let msg = e.to_string();
        assert!(msg.starts_with("a.toml: "), "{msg}");
        assert!(
            msg.contains("best.directions[1][1]") && msg.contains("NaN"),
            "{msg}"
        );
        assert_eq!(e.exit_code(), 2);
    }

    #[test]
    fn a_failed_rename_leaves_no_temporary_file() {
        let dir = scratch("rename");
        let target = dir.join("best.json");
        let out = prepare("--out", &target, &[]).unwrap();
        // The check passed; now the target becomes a directory, so the rename fails
        // after the temporary file was written.
        fs::create_dir(&target).unwrap();
        let e = out.write(b"{}\n").unwrap_err();
        assert!(matches!(e, Error::Environment(_)), "{e:?}");
        assert_eq!(e.exit_code(), 4);
        assert!(e.to_string().contains("--out") && e.to_string().contains("best.json"));
        assert_eq!(entries(&dir), ["best.json"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_vanished_directory_is_an_environment_error() {
        let dir = scratch("vanished");
        let sub = dir.join("sub");
        fs::create_dir(&sub).unwrap();
        let out = prepare("--csv", &sub.join("a.csv"), &[]).unwrap();
        fs::remove_dir(&sub).unwrap();
        let e = out.write(b"x\n").unwrap_err();
        assert!(matches!(e, Error::Environment(_)), "{e:?}");
        assert!(entries(&dir).is_empty());
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_existing_file_keeps_its_permissions() {
        use std::os::unix::fs::PermissionsExt as _;
        let dir = scratch("perms");
        let target = dir.join("a.csv");
        fs::write(&target, "old").unwrap();
        fs::set_permissions(&target, fs::Permissions::from_mode(0o640)).unwrap();
        prepare("--csv", &target, &[])
            .unwrap()
            .write(b"new")
            .unwrap();
        assert_eq!(fs::read_to_string(&target).unwrap(), "new");
        let mode = fs::metadata(&target).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
        assert_eq!(entries(&dir), ["a.csv"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_symlink_loop_is_refused() {
        let dir = scratch("loop");
        std::os::unix::fs::symlink("b", dir.join("a")).unwrap();
        std::os::unix::fs::symlink("a", dir.join("b")).unwrap();
        let e = prepare("--out", &dir.join("a"), &[]).unwrap_err();
        assert!(e.to_string().contains("symlinks"), "{e}");
        assert_eq!(e.exit_code(), 2);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_path_ending_in_a_slash_is_refused() {
        let e = prepare("--out", Path::new("no_such_dir/"), &[]).unwrap_err();
        assert!(e.to_string().contains("names a directory"), "{e}");
    }
}
