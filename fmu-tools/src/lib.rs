//! Packaging of the AweTurbine FMUs: which platform folders a binary goes
//! to ([`Platform`]), the reproducible generation date ([`generation_epoch`]),
//! the `sources/` folder ([`sources`]) and the two archives ([`package`]).
//! The binaries `awe-fmu-package` and `awe-fmu-xml` are thin front ends of
//! this and of [`awe_fmu::xml`] / [`awe_fmu::xml3`].

use awe_fmu::{identity, xml, xml3};
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;

/// What can go wrong while packaging.
#[derive(Debug, thiserror::Error)]
pub enum PackageError {
    /// A committed model description differs from the one the variable
    /// table gives now (the binary would carry a stale GUID or token).
    #[error(
        "modelDescription/{file} is stale ({has}, the variable table gives {now}): \
         run `cargo run -p awe-fmu-tools --bin awe-fmu-xml`, then build the library again"
    )]
    Stale {
        /// The file, relative to `modelDescription/`.
        file: &'static str,
        /// The GUID or token it (and so the binary) carries.
        has: &'static str,
        /// The GUID or token generated now.
        now: &'static str,
    },
    /// A platform name that is none of [`PLATFORMS`].
    #[error("unknown platform `{name}`: expected one of {known}")]
    UnknownPlatform {
        /// The name given.
        name: String,
        /// The known FMI 3.0 platform tuples.
        known: String,
    },
    /// The same platform given twice.
    #[error("platform {name} is given twice")]
    DuplicatePlatform {
        /// Its FMI 3.0 platform tuple.
        name: &'static str,
    },
    /// `SOURCE_DATE_EPOCH` is set but is not whole seconds since 1970.
    #[error("SOURCE_DATE_EPOCH = `{value}` is not a whole number of seconds since 1970-01-01 UTC (0 to 253402300799)")]
    BadSourceDateEpoch {
        /// The value found.
        value: String,
    },
    /// A file could not be read or written.
    #[error("cannot {action} {}: {source}", path.display())]
    Io {
        /// `read`, `create` ...
        action: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// The zip writer failed.
    #[error("cannot write {} ({entry}): {source}", path.display())]
    Zip {
        /// The archive.
        path: PathBuf,
        /// The entry being written.
        entry: String,
        /// The cause.
        #[source]
        source: zip::result::ZipError,
    },
    /// The workspace manifest has no `members = [...]` line to narrow for
    /// `sources/Cargo.toml`.
    #[error("{} has no `members = [` line: cannot write sources/Cargo.toml", path.display())]
    NoMembers {
        /// The workspace manifest.
        path: PathBuf,
    },
}

/// One platform the FMUs can carry a binary for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Platform {
    /// The FMI 3.0 platform tuple, `binaries/<tuple>/` of the FMI 3.0 FMU.
    pub fmi3: &'static str,
    /// The FMI 2.0 platform folder (`linux64`, `win64`; FMI 2.0 names no
    /// ARM platform, and fmpy looks for the FMI 3.0 tuple there).
    pub fmi2: &'static str,
    /// The shared library's extension.
    pub extension: &'static str,
    /// The Rust target that builds it (`scripts/dist`).
    pub rust_target: &'static str,
}

/// Every platform `scripts/dist` builds for, the host's (x86_64 Linux) first.
pub const PLATFORMS: [Platform; 3] = [
    Platform { fmi3: "x86_64-linux", fmi2: "linux64", extension: "so", rust_target: "x86_64-unknown-linux-gnu" },
    Platform {
        fmi3: "aarch64-linux",
        fmi2: "aarch64-linux",
        extension: "so",
        rust_target: "aarch64-unknown-linux-gnu",
    },
    Platform { fmi3: "x86_64-windows", fmi2: "win64", extension: "dll", rust_target: "x86_64-pc-windows-gnu" },
];

impl Platform {
    /// The platform of FMI 3.0 tuple `name`.
    pub fn named(name: &str) -> Result<Platform, PackageError> {
        PLATFORMS.iter().copied().find(|p| p.fmi3 == name).ok_or_else(|| PackageError::UnknownPlatform {
            name: name.to_string(),
            known: PLATFORMS.iter().map(|p| p.fmi3).collect::<Vec<_>>().join(", "),
        })
    }

    /// The library's path in an archive of FMI `version` (2 or 3).
    pub fn entry(&self, version: u8) -> String {
        let folder = if version == 2 { self.fmi2 } else { self.fmi3 };
        format!("binaries/{folder}/{}.{}", identity::MODEL_IDENTIFIER, self.extension)
    }
}

/// Where the generation date came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DateSource {
    /// The `SOURCE_DATE_EPOCH` environment variable.
    SourceDateEpoch,
    /// The committer date of `HEAD` (`git log -1 --format=%ct`).
    Commit,
    /// Neither: [`xml::FALLBACK_GENERATION_EPOCH_S`].
    Fallback,
}

/// The FMUs' `generationDateAndTime` in seconds since 1970 UTC: the
/// reproducible-builds convention `SOURCE_DATE_EPOCH` when it is set
/// (`source_date_epoch`), else the date of the commit checked out in `root`,
/// else a fixed date. So two packagings of one commit are identical.
pub fn generation_epoch(source_date_epoch: Option<&str>, root: &Path) -> Result<(i64, DateSource), PackageError> {
    if let Some(v) = source_date_epoch {
        return match v.trim().parse::<i64>() {
            Ok(s) if (0..=253_402_300_799).contains(&s) => Ok((s, DateSource::SourceDateEpoch)),
            _ => Err(PackageError::BadSourceDateEpoch { value: v.to_string() }),
        };
    }
    let commit = std::process::Command::new("git")
        .arg("-C")
        .arg(root)
        .args(["log", "-1", "--format=%ct"])
        .stderr(std::process::Stdio::null())
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8_lossy(&o.stdout).trim().parse::<i64>().ok());
    Ok(match commit {
        Some(s) => (s, DateSource::Commit),
        None => (xml::FALLBACK_GENERATION_EPOCH_S, DateSource::Fallback),
    })
}

/// Files of the workspace that `sources/` carries: enough to rebuild the
/// library with cargo (the planner and the FMU crate, the committed model
/// descriptions the binary embeds, the embedded default record, the lock
/// file and the licences). Folders are taken whole (their `.rs` files).
const SOURCE_FILES: [&str; 8] = [
    "Cargo.lock",
    "LICENSE-MIT",
    "LICENSE-APACHE",
    "planner/Cargo.toml",
    "planner/data/default_record.csv",
    "fmu/Cargo.toml",
    "modelDescription/modelDescription.xml",
    "modelDescription/fmi3/modelDescription.xml",
];
const SOURCE_DIRS: [&str; 4] = ["planner/src", "planner/benches", "fmu/src", "fmu/benches"];

/// `sources/README.md`: how to rebuild the binaries from `sources/`.
pub const SOURCES_README: &str = "# Sources of the AweTurbine FMU

The FMU is written in Rust, not C: these are the Rust crates that build its
binaries (the planner library `planner/` and the FMU crate `fmu/`, with
`Cargo.lock` and the two committed model descriptions that the binary embeds),
not C sources for an importer to compile. So there is no
`buildDescription.xml` (FMI 3.0) and no `<SourceFiles>` (FMI 2.0): an
importer cannot build this FMU by itself. Rebuilding needs a Rust toolchain
(1.87 or newer, https://rustup.rs):

    cd sources
    cargo build --release -p awe-fmu --lib

gives `target/release/libawe_fmu.so` (Linux), `awe_fmu.dll` (Windows,
`--target x86_64-pc-windows-gnu`) or `libawe_fmu.dylib` (macOS): the file to
put in `binaries/<platform>/` as `AweTurbine.<so|dll|dylib>`. One library
exports both the FMI 2.0 and the FMI 3.0 functions. The released binaries
for Linux are built against glibc 2.17 with cargo-zigbuild
(`cargo zigbuild --release --target x86_64-unknown-linux-gnu.2.17`), see
`scripts/dist` of the repository.
";

/// The `sources/` entries `(path in the archive, bytes)`, sorted, read from
/// the workspace at `root`: the files above, a `Cargo.toml` whose workspace
/// has only the two crates, and [`SOURCES_README`].
pub fn sources(root: &Path) -> Result<Vec<(String, Vec<u8>)>, PackageError> {
    let read = |rel: &str| {
        let path = root.join(rel);
        std::fs::read(&path).map_err(|source| PackageError::Io { action: "read", path, source })
    };
    let mut files: Vec<String> = SOURCE_FILES.iter().map(|s| s.to_string()).collect();
    for dir in SOURCE_DIRS {
        rust_files(root, Path::new(dir), &mut files)?;
    }
    files.sort();
    let mut out = Vec::with_capacity(files.len() + 2);
    for rel in files {
        out.push((format!("sources/{rel}"), read(&rel)?));
    }
    let manifest = String::from_utf8_lossy(&read("Cargo.toml")?).into_owned();
    let members = manifest
        .lines()
        .find(|l| l.trim_start().starts_with("members = ["))
        .ok_or_else(|| PackageError::NoMembers { path: root.join("Cargo.toml") })?;
    let narrowed = manifest.replacen(members, r#"members = ["planner", "fmu"]"#, 1);
    out.push(("sources/Cargo.toml".into(), narrowed.into_bytes()));
    out.push(("sources/README.md".into(), SOURCES_README.as_bytes().to_vec()));
    out.sort();
    Ok(out)
}

/// Appends the `.rs` files under `root/dir` (recursively) to `files`.
fn rust_files(root: &Path, dir: &Path, files: &mut Vec<String>) -> Result<(), PackageError> {
    let path = root.join(dir);
    let entries = std::fs::read_dir(&path).map_err(|source| PackageError::Io { action: "read", path, source })?;
    for e in entries {
        let e = e.map_err(|source| PackageError::Io { action: "read", path: root.join(dir), source })?;
        let rel = dir.join(e.file_name());
        if e.path().is_dir() {
            rust_files(root, &rel, files)?;
        } else if rel.extension().is_some_and(|x| x == "rs") {
            files.push(rel.to_string_lossy().replace('\\', "/"));
        }
    }
    Ok(())
}

/// What to package: the binaries by platform, the archives to write and
/// the workspace the sources come from.
#[derive(Debug, Clone)]
pub struct Package {
    /// One library per platform, each at most once.
    pub binaries: Vec<(Platform, PathBuf)>,
    /// The FMI 2.0 archive.
    pub out2: PathBuf,
    /// The FMI 3.0 archive, if wanted.
    pub out3: Option<PathBuf>,
    /// The workspace root (for `sources/`).
    pub root: PathBuf,
    /// `generationDateAndTime`, seconds since 1970 UTC ([`generation_epoch`]).
    pub epoch_s: i64,
}

/// Writes a zip of `entries` (path, bytes, Unix mode) to `out`, every
/// entry dated 1980-01-01 (the zip epoch), so that the archive depends on
/// its contents only.
fn write_zip(out: &Path, entries: &[(String, Vec<u8>, u32)]) -> Result<(), PackageError> {
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|source| PackageError::Io {
            action: "create",
            path: dir.to_path_buf(),
            source,
        })?;
    }
    let file = std::fs::File::create(out).map_err(|source| PackageError::Io {
        action: "create",
        path: out.to_path_buf(),
        source,
    })?;
    let zip_err = |entry: &str, source| PackageError::Zip { path: out.to_path_buf(), entry: entry.to_string(), source };
    let mut zip = zip::ZipWriter::new(file);
    for (name, data, mode) in entries {
        let opts = SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .last_modified_time(zip::DateTime::default())
            .unix_permissions(*mode);
        zip.start_file(name.as_str(), opts).map_err(|e| zip_err(name, e))?;
        zip.write_all(data).map_err(|e| zip_err(name, zip::result::ZipError::Io(e)))?;
    }
    zip.finish().map_err(|e| zip_err("central directory", e))?;
    Ok(())
}

/// Checks that the committed descriptions are current, then writes the
/// archives of `p`; returns the paths written.
pub fn package(p: &Package) -> Result<Vec<PathBuf>, PackageError> {
    if xml::guid() != identity::GUID {
        return Err(PackageError::Stale { file: "modelDescription.xml", has: identity::GUID, now: xml::guid() });
    }
    if xml3::instantiation_token() != identity::INSTANTIATION_TOKEN {
        return Err(PackageError::Stale {
            file: "fmi3/modelDescription.xml",
            has: identity::INSTANTIATION_TOKEN,
            now: xml3::instantiation_token(),
        });
    }
    for (k, (a, _)) in p.binaries.iter().enumerate() {
        if p.binaries[..k].iter().any(|(b, _)| b == a) {
            return Err(PackageError::DuplicatePlatform { name: a.fmi3 });
        }
    }
    let mut libs = Vec::with_capacity(p.binaries.len());
    for (platform, path) in &p.binaries {
        let bytes =
            std::fs::read(path).map_err(|source| PackageError::Io { action: "read", path: path.clone(), source })?;
        libs.push((*platform, bytes));
    }
    let sources: Vec<(String, Vec<u8>, u32)> =
        sources(&p.root)?.into_iter().map(|(name, data)| (name, data, 0o644)).collect();
    let archive = |version: u8, description: String, documentation: String| {
        let mut entries = vec![("modelDescription.xml".to_string(), description.into_bytes(), 0o644)];
        entries.extend(libs.iter().map(|(platform, bytes)| (platform.entry(version), bytes.clone(), 0o755)));
        entries.push(("documentation/index.html".into(), documentation.into_bytes(), 0o644));
        entries.extend(sources.iter().cloned());
        entries
    };
    let md2 = xml::with_generation_date(&xml::model_description(), p.epoch_s);
    write_zip(&p.out2, &archive(2, md2, xml::documentation_html()))?;
    let mut written = vec![p.out2.clone()];
    if let Some(out3) = &p.out3 {
        let md3 = xml::with_generation_date(&xml3::model_description(), p.epoch_s);
        write_zip(out3, &archive(3, md3, xml3::documentation_page()))?;
        written.push(out3.clone());
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
    }

    #[test]
    fn platforms_name_their_folders() {
        let win = Platform::named("x86_64-windows").unwrap();
        assert_eq!(
            (win.entry(2), win.entry(3)),
            ("binaries/win64/AweTurbine.dll".into(), "binaries/x86_64-windows/AweTurbine.dll".into())
        );
        assert_eq!(PLATFORMS[0].entry(2), "binaries/linux64/AweTurbine.so");
        let e = Platform::named("riscv64-linux").unwrap_err().to_string();
        assert!(e.contains("riscv64-linux") && e.contains("aarch64-linux"), "{e}");
    }

    #[test]
    fn the_generation_date_is_the_epoch_given_else_the_commit_else_fixed() {
        assert_eq!(
            generation_epoch(Some("1700000000"), &root()).unwrap(),
            (1_700_000_000, DateSource::SourceDateEpoch)
        );
        for bad in ["", "soon", "-1", "1e9", "253402300800"] {
            let e = generation_epoch(Some(bad), &root()).unwrap_err().to_string();
            assert!(e.contains(&format!("`{bad}`")), "{e}");
        }
        // a folder in the system's temporary directory: outside any git work tree
        let none = tempfile::tempdir().unwrap();
        assert_eq!(
            generation_epoch(None, none.path()).unwrap(),
            (xml::FALLBACK_GENERATION_EPOCH_S, DateSource::Fallback)
        );
    }

    #[test]
    fn the_sources_hold_both_crates_and_a_two_member_workspace() {
        let s = sources(&root()).unwrap();
        let names: Vec<&str> = s.iter().map(|(n, _)| n.as_str()).collect();
        for must in [
            "sources/Cargo.toml",
            "sources/Cargo.lock",
            "sources/README.md",
            "sources/planner/src/lib.rs",
            "sources/planner/data/default_record.csv",
            "sources/fmu/src/ffi/fmi3/mod.rs",
            "sources/fmu/benches/do_step.rs",
            "sources/modelDescription/fmi3/modelDescription.xml",
        ] {
            assert!(names.contains(&must), "{must} missing from {names:?}");
        }
        assert!(names.windows(2).all(|w| w[0] < w[1]), "sorted, no duplicates");
        let manifest =
            String::from_utf8_lossy(&s.iter().find(|(n, _)| n == "sources/Cargo.toml").unwrap().1).into_owned();
        assert!(manifest.contains(r#"members = ["planner", "fmu"]"#) && manifest.contains("[workspace.package]"));
        // The crates' integration tests stay out; unit tests are part of
        // `src/` (a module's tests beside it, `model/tests/*.rs` too), so
        // that the sources build with `cargo test` as they do here.
        let integration = |n: &&str| n.starts_with("sources/planner/tests/") || n.starts_with("sources/fmu/tests/");
        assert!(!names.iter().any(|n| n.starts_with("sources/cli/") || integration(n)));
        assert!(names.contains(&"sources/fmu/src/model/tests/export_limit.rs"));
    }
}
