//! What both benches need: the logger that explains a failure, the extraction of a packed
//! library from its `.fmu`, symbol resolution, and the statistics of a sample.

use std::hint::black_box;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Prints what an FMU logs (only warnings and errors can occur with loggingOn = 0).
struct StderrLogger;

impl log::Log for StderrLogger {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        eprintln!("[{} {}] {}", record.level(), record.target(), record.args());
    }
    fn flush(&self) {}
}

static LOGGER: StderrLogger = StderrLogger;

/// Routes fmi-sys's logger callback (`callback_logger_handler`) to stderr, warnings and up.
pub fn log_warnings_to_stderr() {
    log::set_logger(&LOGGER).expect("the only logger");
    log::set_max_level(log::LevelFilter::Warn);
}

/// The function a loader resolved, or a panic naming it and the library.
pub fn resolve<T: Copy, E: std::fmt::Display>(f: &Result<T, E>, name: &str, lib: &Path) -> T {
    match f {
        Ok(f) => *f,
        Err(e) => panic!("{name} is not exported by {}: {e}", lib.display()),
    }
}

/// The FMU's modelDescription.xml (which must carry `guid`: the FMU of this source tree), and
/// its `binaries/linux64/<id>.so` extracted into `dir`.
pub fn extract(fmu: &Path, id: &str, guid: &str, dir: &Path) -> (PathBuf, String) {
    let file = std::fs::File::open(fmu)
        .unwrap_or_else(|e| panic!("{}: {e} (run scripts/build first)", fmu.display()));
    let mut archive = zip::ZipArchive::new(file).expect("the FMU is a zip archive");
    let mut xml = String::new();
    archive
        .by_name("modelDescription.xml")
        .expect("modelDescription.xml in the FMU")
        .read_to_string(&mut xml)
        .expect("modelDescription.xml is UTF-8");
    assert!(
        xml.contains(&format!(" guid=\"{guid}\"")),
        "{} is not the FMU of this source tree: run scripts/build",
        fmu.display()
    );
    let mut binary = Vec::new();
    let so = format!("binaries/linux64/{id}.so");
    archive
        .by_name(&so)
        .unwrap_or_else(|e| panic!("{so} in the FMU: {e}"))
        .read_to_end(&mut binary)
        .expect("the binary can be read");
    std::fs::create_dir_all(dir).expect("a temporary directory");
    let path = dir.join(format!("{id}.so"));
    std::fs::write(&path, &binary).expect("the binary can be written");
    (path, xml)
}

/// Median of a sample.
pub fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Median cost of `Instant::now()` + `elapsed()`, the timer's overhead in each timing.
pub fn timer_overhead() -> f64 {
    let samples: Vec<f64> = (0..10_001)
        .map(|_| {
            let start = Instant::now();
            black_box(start.elapsed()).as_nanos() as f64
        })
        .collect();
    median(&samples)
}
