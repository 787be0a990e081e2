//! The scenario library (`scenarios/`, format in `scenarios/README.md`) in each FMU's
//! documentation: per scenario of that FMU its title, description, the fmpy command that runs
//! it from a folder holding the FMU and the input file, the plot `scripts/demo --update-docs`
//! made (`docs/scenarios/<name>.png`), and the input file itself, bundled beside the page.

use std::fmt::Write;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde_json::{Map, Value};

/// `scenarios/<name>/scenario.json`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Scenario {
    fmu: String,
    title: String,
    description: String,
    /// In file order (serde_json's `preserve_order`), as the README's command has them.
    start_values: Map<String, Value>,
    stop_time: f64,
    output_interval: f64,
    /// The outputs the plot shows.
    outputs: Vec<String>,
}

/// The documentation's scenario section and the files it links: (path in the FMU, bytes).
pub struct Section {
    pub html: String,
    pub files: Vec<(String, Vec<u8>)>,
}

/// The repository's top folder (this crate is `tools/pack/`).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn read(path: &Path) -> Result<Vec<u8>, String> {
    std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))
}

/// `words` (each kept whole) as sh lines of at most about 88 characters joined by ` \`, so that
/// the page shows the whole command without a scroll bar and it still pastes into a shell.
fn shell_lines(words: &[String]) -> String {
    let mut lines: Vec<String> = Vec::new();
    for word in words {
        match lines.last_mut() {
            Some(line) if line.len() + 1 + word.len() <= 88 => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(if lines.is_empty() {
                word.clone()
            } else {
                format!("    {word}")
            }),
        }
    }
    lines.join(" \\\n")
}

/// A word as a POSIX shell reads it back: quoted when it holds anything but a plain name.
fn shell_word(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-.+/=:".contains(c))
    {
        s.to_owned()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

/// The section for FMU `id` ("Cone", "Dog"), from every scenario of that FMU.
pub fn section(id: &str) -> Result<Section, String> {
    let dir = root().join("scenarios");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(Result::ok)
        .filter(|e| e.path().join("scenario.json").is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut html = String::from(
        "<h2>Scenarios</h2>\n<p>From the scenario library of clutch-fmu (<code>scenarios/</code> \
         in its repository). Each runs with one fmpy command from a folder holding this FMU \
         and the scenario's input file (bundled here); the plots are of that run.</p>\n",
    );
    let mut files = Vec::new();
    for name in &names {
        let json = read(&dir.join(name).join("scenario.json"))?;
        let s: Scenario = serde_json::from_slice(&json)
            .map_err(|e| format!("scenarios/{name}/scenario.json: {e}"))?;
        if s.fmu != id {
            continue;
        }
        let mut words = vec![
            format!("fmpy simulate {id}.fmu"),
            format!("--input-file {name}.csv"),
        ];
        if !s.start_values.is_empty() {
            words.push("--start-values".into());
            for (k, v) in &s.start_values {
                words.push(format!("{} {}", shell_word(k), shell_word(&v.to_string())));
            }
        }
        words.push(format!("--stop-time {}", s.stop_time));
        words.push(format!("--output-interval {}", s.output_interval));
        words.push(format!("--output-file {name}_result.csv"));
        let command = shell_lines(&words);
        let _ = write!(
            html,
            "<h3>{title}</h3>\n<p>{desc}</p>\n<pre>{cmd}</pre>\n\
             <p>Input file: <a href=\"scenarios/{name}.csv\">{name}.csv</a>. Plotted: \
             <code>{outputs}</code>.</p>\n\
             <figure>\n<img src=\"scenarios/{name}.png\" alt=\"{title}\" style=\"max-width: 100%\">\n\
             <figcaption>{title}</figcaption>\n</figure>\n",
            title = crate::doc::esc(&s.title),
            desc = crate::doc::esc(&s.description),
            cmd = crate::doc::esc(&command),
            outputs = s.outputs.join(", "),
        );
        files.push((
            format!("documentation/scenarios/{name}.csv"),
            read(&dir.join(name).join("input.csv"))?,
        ));
        let png = root().join("docs/scenarios").join(format!("{name}.png"));
        let plot = read(&png).map_err(|e| {
            format!(
                "{e} (a new scenario's plot: run .venv/bin/python scripts/demo.py --update-docs)"
            )
        })?;
        files.push((format!("documentation/scenarios/{name}.png"), plot));
    }
    Ok(Section { html, files })
}
