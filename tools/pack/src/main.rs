//! Packs `fmu/Cone.fmu` and `fmu/Dog.fmu`, each with `modelDescription.xml`, the shared library of
//! each platform built (`binaries/linux64/<Model>.so`, `binaries/win64/<Model>.dll`),
//! `documentation/index.html` with plots of a run per kind of
//! configuration and the scenarios of `scenarios/` with their input files, and the reference
//! result of the default experiment
//! (`extra/org.fmi-standard.fmi-ls-ref/`, see [`mod@reference`]).
//!
//! ```text
//! pack --lib linux64=<libclutch_fmu.so> --lib win64=<clutch_fmu.dll> --out fmu
//! pack --write-model-descriptions modelDescription     # refresh the checked-in XML
//! ```

mod cone_runs;
mod doc;
mod dog_runs;
mod plot;
mod reference;
mod runs;
mod scenarios;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clutch_fmu::instance::Model;
use clutch_fmu::models::PANIC_TEST_MESSAGE;
use clutch_fmu::models::cone::Cone;
use clutch_fmu::models::dog::Dog;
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
    let descriptions = [
        ("Cone", &Cone::description().xml),
        ("Dog", &Dog::description().xml),
    ];
    if let Some(dir) = md_dir {
        std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
        for (id, xml) in descriptions {
            let path = dir.join(format!("{id}.xml"));
            std::fs::write(&path, xml).map_err(|e| e.to_string())?;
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
        check_library(platform, &path, &bytes)?;
        if binaries.iter().any(|(p, _)| p.name == platform.name) {
            return Err(format!("--lib {}=...: given twice", platform.name));
        }
        binaries.push((platform, bytes));
    }
    std::fs::create_dir_all(&out).map_err(|e| e.to_string())?;

    pack::<Cone>(
        &out,
        &binaries,
        include_str!("cone.html"),
        &cone_runs::plots()?,
    )?;
    pack::<Dog>(
        &out,
        &binaries,
        include_str!("dog.html"),
        &dog_runs::plots()?,
    )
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

/// Refuses a library that is not one of `platform` (by its magic bytes) or that was built with
/// the feature `panic-test` (it holds [`PANIC_TEST_MESSAGE`]; tests only, never packed).
fn check_library(platform: &Platform, path: &Path, bytes: &[u8]) -> Result<(), String> {
    if !bytes.starts_with(platform.magic) {
        return Err(format!(
            "--lib {}={}: not a {} library (it does not start with {:?})",
            platform.name,
            path.display(),
            platform.name,
            String::from_utf8_lossy(platform.magic)
        ));
    }
    let marker = PANIC_TEST_MESSAGE.as_bytes();
    if bytes.windows(marker.len()).any(|w| w == marker) {
        return Err(format!(
            "--lib {}={}: built with the feature panic-test, for tests only; build it with \
             scripts/build",
            platform.name,
            path.display()
        ));
    }
    Ok(())
}

/// Writes `<out>/<id>.fmu` with the library of each platform in `binaries` and says so.
fn pack<M: Model>(
    out: &Path,
    binaries: &[(&Platform, Vec<u8>)],
    body: &str,
    plots: &[(&str, String)],
) -> Result<(), String> {
    let d = M::description();
    let id = d.info.identifier;
    let scenarios = scenarios::section(id)?;
    let platforms: Vec<(&str, &str)> = binaries.iter().map(|(p, _)| (p.name, p.runs_on)).collect();
    let html = doc::page(d, body, plots, &scenarios.html, &platforms);
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        ("modelDescription.xml".into(), d.xml.clone().into_bytes()),
        ("documentation/index.html".into(), html.into_bytes()),
        (
            format!("{}/fmi-ls-manifest.xml", reference::FOLDER),
            reference::manifest::<M>().into_bytes(),
        ),
        (
            format!("{}/{}", reference::FOLDER, reference::result_name(id)),
            reference::default_result::<M>()?.into_bytes(),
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
        d.guid,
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

    #[test]
    fn a_panic_test_library_or_the_wrong_format_is_refused() {
        let (linux, windows) = (&PLATFORMS[0], &PLATFORMS[1]);
        let path = Path::new("lib");
        let elf = b"\x7fELF rest of a library".to_vec();
        assert_eq!(check_library(linux, path, &elf), Ok(()));
        let err = check_library(windows, path, &elf).unwrap_err();
        assert!(err.contains("not a win64 library"), "{err}");
        let mut panicky = elf.clone();
        panicky.extend_from_slice(PANIC_TEST_MESSAGE.as_bytes());
        let err = check_library(linux, path, &panicky).unwrap_err();
        assert!(err.contains("built with the feature panic-test"), "{err}");
    }
}
