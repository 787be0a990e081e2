//! Packs `fmu/<id>.fmu` for every registered model (`clutch_fmu::models::MODELS`: Cone.fmu and
//! Dog.fmu), each with `modelDescription.xml`, the shared library of each platform built
//! (`binaries/linux64/<id>.so`, `binaries/win64/<id>.dll`), `documentation/index.html` with the
//! model's own content (plots of a run per kind of configuration, see [`mod@pages`]) and the
//! scenarios of `scenarios/` with their input files, and the reference result of the default
//! experiment (`extra/org.fmi-standard.fmi-ls-ref/`, see [`mod@reference`]).
//!
//! It refuses a model whose GUID is no longer the hash of its description ([`check_guid`]),
//! and a library of another platform, a test build, or one that does not hold the GUID of
//! each model, a stale library ([`check_library`]).
//!
//! ```text
//! pack --lib linux64=<libclutch_fmu.so> --lib win64=<clutch_fmu.dll> --out fmu
//! pack --write-model-descriptions modelDescription     # refresh the checked-in XML
//! ```

mod cone_runs;
mod doc;
mod dog_runs;
mod pages;
mod plot;
mod reference;
mod runs;
mod scenarios;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clutch_fmu::models::{MODELS, PANIC_TEST_MESSAGE, Registered};
use zip::write::SimpleFileOptions;

fn main() -> ExitCode {
    match run(std::env::args().skip(1).collect()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("pack: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: Vec<String>) -> Result<(), String> {
    let mut libs = Vec::new();
    let mut out = PathBuf::from("fmu");
    let mut md_dir = None;
    let mut it = args.into_iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--lib" => libs.push(platform_library(it.next())?),
            "--out" => out = it.next().map(PathBuf::from).ok_or("--out needs a folder")?,
            "--write-model-descriptions" => {
                md_dir = Some(it.next().map(PathBuf::from).ok_or("needs a folder")?)
            }
            other => return Err(format!("unknown argument {other}")),
        }
    }
    for model in MODELS {
        check_guid(model.identifier(), model.guid(), &model.unsigned_xml())?;
    }
    // One library serves every registered model: each binary holds every GUID.
    let guids: Vec<(&str, &str)> = MODELS.iter().map(|m| (m.identifier(), m.guid())).collect();
    if let Some(dir) = md_dir {
        std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
        for model in MODELS {
            let path = dir.join(format!("{}.xml", model.identifier()));
            std::fs::write(&path, model.xml()).map_err(|e| e.to_string())?;
            println!("wrote {}", path.display());
        }
        return Ok(());
    }
    if libs.is_empty() {
        return Err("--lib PLATFORM=PATH is required (at least one platform)".into());
    }
    let mut binaries: Vec<(&Platform, Vec<u8>)> = Vec::new();
    for (platform, path) in libs {
        let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        check_library(platform, &path, &bytes, &guids)?;
        if binaries.iter().any(|(p, _)| p.name == platform.name) {
            return Err(format!("--lib {}=...: given twice", platform.name));
        }
        binaries.push((platform, bytes));
    }
    std::fs::create_dir_all(&out).map_err(|e| e.to_string())?;
    for model in MODELS {
        pack(model, &out, &binaries)?;
    }
    Ok(())
}

/// An FMI 2.0 platform (FMI 2.0 section 2.3) that `scripts/build` builds for.
struct Platform {
    /// The folder under `binaries/`.
    name: &'static str,
    /// The file extension of its shared libraries.
    ext: &'static str,
    /// The first bytes of such a library (ELF, PE).
    magic: &'static [u8],
    /// Where the binary `scripts/build` makes for it loads (README "Platforms").
    runs_on: &'static str,
}

const PLATFORMS: [Platform; 2] = [
    Platform {
        name: "linux64",
        ext: "so",
        magic: b"\x7fELF",
        runs_on: "x86-64 Linux with glibc 2.17 or later",
    },
    Platform {
        name: "win64",
        ext: "dll",
        magic: b"MZ",
        runs_on: "x64 Windows 10 or later",
    },
];

/// `--lib PLATFORM=PATH`: the platform (one of [`PLATFORMS`]) and the library's path.
fn platform_library(arg: Option<String>) -> Result<(&'static Platform, PathBuf), String> {
    let arg = arg.ok_or("--lib needs PLATFORM=PATH")?;
    let (platform, path) = arg
        .split_once('=')
        .ok_or_else(|| format!("--lib {arg}: expected PLATFORM=PATH, e.g. linux64=lib.so"))?;
    let known = PLATFORMS
        .iter()
        .find(|p| p.name == platform)
        .ok_or_else(|| {
            let names: Vec<&str> = PLATFORMS.iter().map(|p| p.name).collect();
            format!(
                "--lib {arg}: unknown platform {platform} (known: {})",
                names.join(", ")
            )
        })?;
    Ok((known, PathBuf::from(path)))
}

/// Refuses model `id` when its GUID, a literal in the library's source, is not the hash of
/// its description without it, `unsigned_xml` (the interface changed since it was written).
fn check_guid(id: &str, guid: &str, unsigned_xml: &str) -> Result<(), String> {
    let hash = uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_OID, unsigned_xml.as_bytes());
    let hash = format!("{{{hash}}}");
    if guid != hash {
        return Err(format!(
            "the interface of {id} changed: its GUID {guid} is no longer the hash of its \
             description; write guid: \"{hash}\" into its ModelInfo (src/models/), rebuild the \
             libraries (scripts/build) and refresh modelDescription/"
        ));
    }
    Ok(())
}

/// Refuses a library that is not one of `platform` (by its magic bytes), that was built with
/// the feature `panic-test` (it holds [`PANIC_TEST_MESSAGE`]; tests only, never packed), or
/// that does not hold the GUID of each model of `guids` (model identifier, GUID): one built
/// from other sources than this packer, whose `fmi2Instantiate` would refuse the description
/// packed beside it.
fn check_library(
    platform: &Platform,
    path: &Path,
    bytes: &[u8],
    guids: &[(&str, &str)],
) -> Result<(), String> {
    if !bytes.starts_with(platform.magic) {
        return Err(format!(
            "--lib {}={}: not a {} library (it does not start with {:?})",
            platform.name,
            path.display(),
            platform.name,
            String::from_utf8_lossy(platform.magic)
        ));
    }
    if contains(bytes, PANIC_TEST_MESSAGE.as_bytes()) {
        return Err(format!(
            "--lib {}={}: built with the feature panic-test, for tests only; build it with \
             scripts/build",
            platform.name,
            path.display()
        ));
    }
    for (id, guid) in guids {
        if !contains(bytes, guid.as_bytes()) {
            return Err(format!(
                "--lib {}={}: the {} library does not hold {id}'s GUID {guid}, the one of the \
                 description packed beside it: a stale library, built from other sources than \
                 this packer; rebuild it with scripts/build",
                platform.name,
                path.display(),
                platform.name,
            ));
        }
    }
    Ok(())
}

fn contains(haystack: &[u8], needle: &[u8]) -> bool {
    haystack.windows(needle.len()).any(|w| w == needle)
}

/// Writes `<out>/<id>.fmu` of `model` with the library of each platform in `binaries` and
/// says so.
fn pack(
    model: &dyn Registered,
    out: &Path,
    binaries: &[(&Platform, Vec<u8>)],
) -> Result<(), String> {
    let id = model.identifier();
    let scenarios = scenarios::section(id)?;
    let content = pages::content(model)?;
    let platforms: Vec<(&str, &str)> = binaries.iter().map(|(p, _)| (p.name, p.runs_on)).collect();
    let html = doc::page(
        model,
        &content.body,
        &content.plots,
        &scenarios.html,
        &platforms,
    )?;
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        (
            "modelDescription.xml".into(),
            model.xml().as_bytes().to_vec(),
        ),
        ("documentation/index.html".into(), html.into_bytes()),
        (
            format!("{}/fmi-ls-manifest.xml", reference::FOLDER),
            reference::manifest(model).into_bytes(),
        ),
        (
            format!("{}/{}", reference::FOLDER, reference::result_name(id)),
            reference::default_result(model)?.into_bytes(),
        ),
    ];
    let mut packed = Vec::new();
    for (platform, bytes) in binaries {
        let name = format!("binaries/{}/{id}.{}", platform.name, platform.ext);
        packed.push(format!("{name} ({} bytes)", bytes.len()));
        entries.push((name, bytes.clone()));
    }
    entries.extend(scenarios.files);
    let path = out.join(format!("{id}.fmu"));
    write_fmu(&path, &entries)?;
    println!(
        "packed {} (GUID {}) with {}",
        path.display(),
        model.guid(),
        packed.join(", ")
    );
    Ok(())
}

fn write_fmu(path: &Path, entries: &[(String, Vec<u8>)]) -> Result<(), String> {
    let file = std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    // Fixed timestamps: the same sources give the same archive.
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    for (name, data) in entries {
        zip.start_file(name, options).map_err(|e| e.to_string())?;
        zip.write_all(data).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    // Made up, as the check takes any.
    const CONE: &str = "{11111111-397a-5934-8a4c-279997f0992e}";
    const DOG: &str = "{22222222-89b0-5128-b741-75bbf0dd2c6d}";
    const GUIDS: [(&str, &str); 2] = [("Cone", CONE), ("Dog", DOG)];

    /// A fake library: `magic`, then `parts` amid other bytes.
    fn library(magic: &[u8], parts: &[&str]) -> Vec<u8> {
        let mut bytes = magic.to_vec();
        for part in parts {
            bytes.extend_from_slice(b" code ");
            bytes.extend_from_slice(part.as_bytes());
        }
        bytes.extend_from_slice(b" rest of a library");
        bytes
    }

    #[test]
    fn a_panic_test_library_or_the_wrong_format_is_refused() {
        let (linux, windows) = (&PLATFORMS[0], &PLATFORMS[1]);
        let path = Path::new("lib");
        let elf = library(b"\x7fELF", &[CONE, DOG]);
        assert_eq!(check_library(linux, path, &elf, &GUIDS), Ok(()));
        let err = check_library(windows, path, &elf, &GUIDS).unwrap_err();
        assert!(err.contains("not a win64 library"), "{err}");
        let panicky = library(b"\x7fELF", &[CONE, DOG, PANIC_TEST_MESSAGE]);
        let err = check_library(linux, path, &panicky, &GUIDS).unwrap_err();
        assert!(err.contains("built with the feature panic-test"), "{err}");
    }

    #[test]
    fn a_library_without_the_guid_of_each_model_is_refused() {
        let windows = &PLATFORMS[1];
        let path = Path::new("old/clutch_fmu.dll");
        let both = library(b"MZ", &[DOG, CONE]);
        assert_eq!(check_library(windows, path, &both, &GUIDS), Ok(()));
        // Built before the Dog's interface changed: it holds the Dog's old GUID.
        let stale = library(b"MZ", &[CONE, "{33333333-89b0-5128-b741-75bbf0dd2c6d}"]);
        let err = check_library(windows, path, &stale, &GUIDS).unwrap_err();
        for part in [
            "win64=old/clutch_fmu.dll",
            "Dog's GUID",
            DOG,
            "stale library",
        ] {
            assert!(err.contains(part), "{part} in {err}");
        }
        let neither = library(b"MZ", &[]);
        let err = check_library(windows, path, &neither, &GUIDS).unwrap_err();
        assert!(err.contains(CONE), "{err}");
        // A GUID cut in two (a library holds it whole) is not found.
        let cut = library(b"MZ", &[CONE, &DOG[..20], &DOG[20..]]);
        assert!(check_library(windows, path, &cut, &GUIDS).is_err());
    }

    #[test]
    fn a_guid_that_is_not_the_content_hash_is_refused() {
        for model in MODELS {
            let (id, guid, xml) = (model.identifier(), model.guid(), model.unsigned_xml());
            assert_eq!(check_guid(id, guid, &xml), Ok(()));
            // A changed interface under the GUID it had.
            let err = check_guid(id, guid, &xml.replace("</ModelVariables>", "")).unwrap_err();
            for part in [&format!("interface of {id} changed"), guid] {
                assert!(err.contains(part), "{part} in {err}");
            }
        }
        let cone = clutch_fmu::models::find("Cone").expect("registered");
        let err = check_guid("Cone", CONE, &cone.unsigned_xml()).unwrap_err();
        for part in ["interface of Cone changed", CONE, cone.guid()] {
            assert!(err.contains(part), "{part} in {err}");
        }
    }
}
