//! `documentation/index.html` of an FMU: what the model is, its interface and parameters
//! (from the variable table, so they cannot drift from the model description), the equations
//! in brief (a hand-written fragment per model), plots of a run per kind of configuration, and
//! the scenarios of the library.

use std::fmt::Write;

use clutch_fmu::model_description::Description;
use clutch_fmu::variables::{Causality, EnumType, Field, Kind, Shape, Slot, Variability};

/// Escapes text for HTML.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A number as the shortest round-trip text, with its display-unit value when there is one.
fn value_text(v: f64, kind: &Kind) -> String {
    let mut s = format!("{v}");
    if let Kind::Real {
        quantity: Some(q), ..
    } = kind
        && let Some(du) = q.display_unit
        && let Some(d) = q.unit.display_units.iter().find(|d| d.name == du)
    {
        let shown = d.factor * v + d.offset;
        let _ = write!(s, " ({} {du})", round_sig(shown));
    }
    s
}

fn round_sig(x: f64) -> String {
    let text = format!("{x:.6}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text.is_empty() || text == "-" {
        "0".into()
    } else {
        text.into()
    }
}

/// The start value of a field as shown in the tables: tables without their unused tail.
fn start_text<V: Default>(field: &Field<V>) -> String {
    let start = V::default();
    match (field.slot)(&start) {
        Slot::Real(values) => match field.shape {
            Shape::Scalar => value_text(values[0], &field.meta.kind),
            Shape::Vector(_) => {
                let used = trimmed(values);
                format!("[{}]", join(used))
            }
            Shape::Matrix(_, cols) => {
                let rows: Vec<&[f64]> = values.chunks(cols).collect();
                let nrows = rows
                    .iter()
                    .rposition(|r| r.iter().any(|&x| x != 0.0))
                    .map_or(0, |i| i + 1);
                let ncols = rows.iter().map(|r| trimmed(r).len()).max().unwrap_or(0);
                let shown: Vec<String> = rows[..nrows].iter().map(|r| join(&r[..ncols])).collect();
                format!("[{}]", shown.join("; "))
            }
        },
        Slot::Integer(values) => match field.meta.kind {
            Kind::Enumeration(e) => {
                format!("{} ({})", e.item_name(values[0]).unwrap_or("?"), values[0])
            }
            _ => values[0].to_string(),
        },
        Slot::Boolean(values) => values[0].to_string(),
    }
}

fn trimmed(values: &[f64]) -> &[f64] {
    let n = values.iter().rposition(|&x| x != 0.0).map_or(0, |i| i + 1);
    &values[..n.max(1)]
}

fn join(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| v.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

fn unit_text(kind: &Kind) -> String {
    match kind {
        Kind::Real {
            quantity: Some(q), ..
        } => match q.display_unit {
            Some(du) => format!("{} ({du})", q.unit.name),
            None => q.unit.name.to_owned(),
        },
        Kind::Real { .. } => String::new(),
        Kind::Integer { .. } => "Integer".into(),
        Kind::Boolean => "Boolean".into(),
        Kind::Enumeration(e) => {
            let items: Vec<&str> = e.items.iter().map(|(n, _)| *n).collect();
            format!("{} {{{}}}", e.name, items.join(", "))
        }
    }
}

fn field_name<V>(field: &Field<V>) -> String {
    match field.shape {
        Shape::Scalar => field.name.to_owned(),
        Shape::Vector(n) => format!("{}[1..{n}]", field.name),
        Shape::Matrix(r, c) => format!("{}[1..{r},1..{c}]", field.name),
    }
}

fn table<V: Default>(out: &mut String, fields: &[&Field<V>], with_start: bool) {
    out.push_str("<table>\n<tr><th>name</th><th>unit</th>");
    if with_start {
        out.push_str("<th>default</th><th>variability</th>");
    }
    out.push_str("<th>meaning</th></tr>\n");
    for f in fields {
        let _ = write!(
            out,
            "<tr><td><code>{}</code></td><td>{}</td>",
            esc(&field_name(f)),
            esc(&unit_text(&f.meta.kind))
        );
        if with_start {
            let variability = match f.meta.variability {
                Variability::Fixed => "fixed",
                Variability::Tunable => "tunable",
                Variability::Discrete => "discrete",
                Variability::Continuous => "continuous",
            };
            let _ = write!(
                out,
                "<td>{}</td><td>{variability}</td>",
                esc(&start_text(f))
            );
        }
        let mut meaning = esc(f.description.trim());
        if let Kind::Enumeration(e) = f.meta.kind {
            // fmpy's command line and most tools' dialogs take the integer.
            let _ = write!(meaning, "<br>{}", esc(&enumeration_values(e)));
        }
        let _ = writeln!(out, "<td>{meaning}</td></tr>");
    }
    out.push_str("</table>\n");
}

/// The values of an enumeration's items: `1 = Fixed, 2 = VelocityDependent, ...`.
fn enumeration_values(e: &EnumType) -> String {
    let items: Vec<String> = (1..)
        .zip(e.items)
        .map(|(value, (name, _))| format!("{value} = {name}"))
        .collect();
    items.join(", ")
}

/// The complete page.
pub fn page<V: Default>(
    d: &Description<V>,
    body: &str,
    plots: &[(&str, String)],
    scenarios: &str,
    platforms: &[(&str, &str)],
) -> String {
    let info = d.info;
    let by = |c: Causality| -> Vec<&Field<V>> {
        info.fields
            .iter()
            .filter(|f| f.meta.causality == c)
            .collect()
    };
    let mut out = String::new();
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>{id}.fmu</title>\n<style>\n\
         body {{ font-family: sans-serif; max-width: 60em; margin: 2em auto; line-height: 1.45; }}\n\
         table {{ border-collapse: collapse; margin: 1em 0; }}\n\
         td, th {{ border: 1px solid #ccc; padding: 0.25em 0.5em; vertical-align: top; }}\n\
         th {{ background: #f0f0f0; }}\n\
         pre {{ background: #f6f6f6; padding: 0.8em; overflow-x: auto; }}\n\
         </style>\n</head>\n<body>\n<h1>{id}.fmu</h1>\n<p>{desc}</p>\n\
         <p>FMI 2.0 Co-Simulation, generated by clutch-fmu {version}. GUID <code>{guid}</code>.\n\
         Default experiment: 0 to {stop} s, communication step {step} s, tolerance {tol}.</p>\n\
         <p>FMU state: <code>fmi2GetFMUstate</code> and <code>fmi2SetFMUstate</code> copy and \
         restore the whole instance (a restored instance continues bit for bit), and \
         <code>fmi2SerializeFMUstate</code> writes a position-independent, versioned and \
         checksummed form, tied to this GUID, that another process can restore; \
         <code>fmi2DeSerializeFMUstate</code> rejects a damaged or foreign one with a \
         message.</p>\n",
        id = info.identifier,
        desc = esc(info.description),
        version = env!("CARGO_PKG_VERSION"),
        guid = d.guid,
        stop = info.default_experiment.stop_time,
        step = info.default_experiment.step_size,
        tol = info.default_experiment.tolerance,
    );
    let binaries: Vec<String> = platforms
        .iter()
        .map(|(name, runs_on)| format!("<code>{name}</code> ({})", esc(runs_on)))
        .collect();
    let _ = writeln!(out, "<p>Binaries: {}.</p>", binaries.join(", "));
    out.push_str(body);
    for (caption, svg) in plots {
        let _ = write!(
            out,
            "<figure>\n{svg}\n<figcaption>{}</figcaption>\n</figure>\n",
            esc(caption)
        );
    }
    out.push_str(scenarios);
    out.push_str("<h2>Inputs</h2>\n");
    table(&mut out, &by(Causality::Input), true);
    out.push_str("<h2>Outputs</h2>\n");
    table(&mut out, &by(Causality::Output), false);
    out.push_str(
        "<h2>Parameters</h2>\n<p>Fixed parameters can be set before \
         <code>fmi2ExitInitializationMode</code>; tunable ones also between steps, effective \
         from the next step. Tables are fixed-capacity arrays with a length parameter; \
         elements beyond the length are ignored.</p>\n",
    );
    table(&mut out, &by(Causality::Parameter), true);
    out.push_str("</body>\n</html>\n");
    out
}
