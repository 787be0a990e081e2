//! Packs `fmu/<Model>.fmu`: `modelDescription.xml`, the shared library as
//! `binaries/linux64/<Model>.so`, and `documentation/index.html` with plots of the default run.
//!
//! ```text
//! pack --lib target/release/libclutch_fmu.so --out fmu
//! pack --write-model-descriptions modelDescription     # refresh the checked-in XML
//! ```

mod doc;
mod plot;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clutch_fmu::instance::{Experiment, Model};
use clutch_fmu::integrator::StepReport;
use clutch_fmu::models::cone::{Cone, ConeVariables};
use zip::write::SimpleFileOptions;

const RPM: f64 = 30.0 / std::f64::consts::PI;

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
    let mut lib = None;
    let mut out = PathBuf::from("fmu");
    let mut md_dir = None;
    let mut it = args.into_iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--lib" => lib = it.next().map(PathBuf::from),
            "--out" => out = it.next().map(PathBuf::from).ok_or("--out needs a folder")?,
            "--write-model-descriptions" => {
                md_dir = Some(it.next().map(PathBuf::from).ok_or("needs a folder")?)
            }
            other => return Err(format!("unknown argument {other}")),
        }
    }
    if let Some(dir) = md_dir {
        std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
        let path = dir.join("Cone.xml");
        std::fs::write(&path, &Cone::description().xml).map_err(|e| e.to_string())?;
        println!("wrote {}", path.display());
        return Ok(());
    }
    let lib = lib.ok_or("--lib <path to libclutch_fmu.so> is required")?;
    let binary = std::fs::read(&lib).map_err(|e| format!("{}: {e}", lib.display()))?;
    std::fs::create_dir_all(&out).map_err(|e| e.to_string())?;

    let d = Cone::description();
    let html = doc::page(d, include_str!("cone.html"), &cone_plots()?);
    let path = out.join("Cone.fmu");
    write_fmu(&path, "Cone", &d.xml, &binary, &html)?;
    println!("packed {} (GUID {})", path.display(), d.guid);
    Ok(())
}

fn write_fmu(path: &Path, id: &str, xml: &str, binary: &[u8], html: &str) -> Result<(), String> {
    let file = std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    // Fixed timestamps: the same sources give the same archive.
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), xml.as_bytes()),
        (format!("binaries/linux64/{id}.so"), binary),
        ("documentation/index.html".into(), html.as_bytes()),
    ];
    for (name, data) in entries {
        zip.start_file(name, options).map_err(|e| e.to_string())?;
        zip.write_all(data).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(())
}

/// The default experiment of Cone.fmu, run through the model itself, plotted.
fn cone_plots() -> Result<Vec<(&'static str, String)>, String> {
    let exp = Cone::description().info.default_experiment;
    let mut v = ConeVariables::default();
    let experiment = Experiment {
        start_time: exp.start_time,
        stop_time: Some(exp.stop_time),
        tolerance: exp.tolerance,
    };
    let mut cone = Cone::initialize(&v, &experiment, &mut StepReport::default())?;
    cone.write_outputs(&mut v);
    let mut report = StepReport::default();
    let mut rows = vec![(exp.start_time, v.clone())];
    let steps = ((exp.stop_time - exp.start_time) / exp.step_size).round() as usize;
    for k in 1..=steps {
        let t = exp.start_time + k as f64 * exp.step_size;
        cone.do_step(&v, t, &mut report)?;
        cone.write_outputs(&mut v);
        rows.push((t, v.clone()));
    }
    let series = |f: fn(&ConeVariables) -> f64| -> Vec<(f64, f64)> {
        rows.iter().map(|(t, v)| (*t, f(v))).collect()
    };
    let panels = [
        plot::Panel {
            y_label: "speed [rpm]",
            series: vec![
                ("w_B", series(|v| v.w_B * RPM)),
                ("w_F", series(|v| v.w_F * RPM)),
            ],
        },
        plot::Panel {
            y_label: "slip w [rpm]",
            series: vec![("w", series(|v| v.w * RPM))],
        },
        plot::Panel {
            y_label: "torque [N.m]",
            series: vec![("tau", series(|v| v.tau)), ("tau_K", series(|v| v.tau_K))],
        },
        plot::Panel {
            y_label: "dissipated E_loss [J]",
            series: vec![("E_loss", series(|v| v.E_loss))],
        },
        plot::Panel {
            y_label: "locked [0/1]",
            series: vec![("locked", series(|v| f64::from(u8::from(v.locked))))],
        },
    ];
    let svg = plot::panels("Cone.fmu default run: slip, then lock", &panels)?;
    Ok(vec![(
        "Default run (fmpy simulate Cone.fmu): the slip falls linearly under kinetic friction until the shafts lock.",
        svg,
    )])
}
