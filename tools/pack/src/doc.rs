//! `documentation/index.html` of an FMU: what the model is, its interface and parameters
//! (from the registered model's scalar variables, so they cannot drift from the model
//! description), the model's own content ([`crate::pages`]: the equations in brief and plots of
//! a run per kind of configuration), and the scenarios of the library.

use std::fmt::Write;

use clutch_fmu::models::Registered;
use clutch_fmu::variables::{Causality, EnumType, Kind, ScalarVariable, Shape, Value, Variability};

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

/// One declared variable of the model, a row of the tables: a scalar, or a vector or matrix,
/// whose elements FMI 2.0 lists as scalar variables with the structured names `name[i]` and
/// `name[i,j]` (row-major), in consecutive value references (section 2.2.9).
struct Declared<'a> {
    name: &'a str,
    shape: Shape,
    /// Its scalar variables, in value-reference order; they share the meta and description.
    elements: &'a [ScalarVariable<'static>],
}

impl Declared<'_> {
    fn first(&self) -> &ScalarVariable<'static> {
        &self.elements[0]
    }
}

/// The name a structured name is an element of (`x` of `x[2,3]`).
fn base_name(name: &str) -> &str {
    name.split_once('[').map_or(name, |(base, _)| base)
}

/// The shape of a declared variable from the name of its last element: `x` a scalar, `x[n]`
/// a vector of n, `x[r,c]` an r by c matrix.
fn shape(last: &str) -> Result<Shape, String> {
    let Some((_, index)) = last.split_once('[') else {
        return Ok(Shape::Scalar);
    };
    let bad = || {
        format!(
            "scalar variable {last}: not a structured name name[i] or name[i,j] (FMI 2.0 \
             section 2.2.9)"
        )
    };
    let index = index.strip_suffix(']').ok_or_else(bad)?;
    let number = |s: &str| s.parse::<usize>().map_err(|_| bad());
    match index.split_once(',') {
        None => Ok(Shape::Vector(number(index)?)),
        Some((rows, cols)) => Ok(Shape::Matrix(number(rows)?, number(cols)?)),
    }
}

/// The declared variables behind `variables` (in value-reference order): each run of
/// consecutive elements of one name.
fn declared<'a>(variables: &'a [ScalarVariable<'static>]) -> Result<Vec<Declared<'a>>, String> {
    let mut out = Vec::new();
    let mut rest = variables;
    while let Some(first) = rest.first() {
        let name = base_name(&first.name);
        let n = rest
            .iter()
            .take_while(|v| base_name(&v.name) == name)
            .count();
        let (elements, tail) = rest.split_at(n);
        let last = &elements[n - 1].name;
        let shape = shape(last)?;
        if shape.elements() != n {
            return Err(format!(
                "{name} has {n} scalar variables in a row, but its last, {last}, makes it \
                 {} elements",
                shape.elements()
            ));
        }
        out.push(Declared {
            name,
            shape,
            elements,
        });
        rest = tail;
    }
    Ok(out)
}

/// The start value of a declared variable as shown in the tables: tables without their unused
/// tail.
fn start_text(d: &Declared) -> String {
    let kind = &d.first().meta.kind;
    match d.first().start {
        Value::Real(_) => {
            let values: Vec<f64> = d
                .elements
                .iter()
                .filter_map(|e| match e.start {
                    Value::Real(x) => Some(x),
                    _ => None,
                })
                .collect();
            real_start_text(&values, d.shape, kind)
        }
        Value::Integer(first) => match kind {
            Kind::Enumeration(e) => format!("{} ({first})", e.item_name(first).unwrap_or("?")),
            _ => first.to_string(),
        },
        Value::Boolean(first) => first.to_string(),
    }
}

/// [`start_text`] of a Real variable whose elements start at `values`.
fn real_start_text(values: &[f64], shape: Shape, kind: &Kind) -> String {
    match shape {
        Shape::Scalar => value_text(values[0], kind),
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

/// The name of a declared variable with the range of its elements' indices.
fn declared_name(d: &Declared) -> String {
    match d.shape {
        Shape::Scalar => d.name.to_owned(),
        Shape::Vector(n) => format!("{}[1..{n}]", d.name),
        Shape::Matrix(r, c) => format!("{}[1..{r},1..{c}]", d.name),
    }
}

fn table(out: &mut String, rows: &[&Declared], with_start: bool) {
    out.push_str("<table>\n<tr><th>name</th><th>unit</th>");
    if with_start {
        out.push_str("<th>default</th><th>variability</th>");
    }
    out.push_str("<th>meaning</th></tr>\n");
    for d in rows {
        let meta = d.first().meta;
        let _ = write!(
            out,
            "<tr><td><code>{}</code></td><td>{}</td>",
            esc(&declared_name(d)),
            esc(&unit_text(&meta.kind))
        );
        if with_start {
            let variability = match meta.variability {
                Variability::Fixed => "fixed",
                Variability::Tunable => "tunable",
                Variability::Discrete => "discrete",
                Variability::Continuous => "continuous",
            };
            let _ = write!(
                out,
                "<td>{}</td><td>{variability}</td>",
                esc(&start_text(d))
            );
        }
        let mut meaning = esc(d.first().description);
        if let Kind::Enumeration(e) = meta.kind {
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

/// The complete page of `model`, with its own `body` and `plots` (caption, SVG) after the
/// header, the scenario section `scenarios`, and the `platforms` (name, where it runs) of the
/// binaries packed.
pub fn page(
    model: &dyn Registered,
    body: &str,
    plots: &[(&str, String)],
    scenarios: &str,
    platforms: &[(&str, &str)],
) -> Result<String, String> {
    let variables = model.variables();
    let declared = declared(&variables)?;
    let by = |c: Causality| -> Vec<&Declared> {
        declared
            .iter()
            .filter(|d| d.first().meta.causality == c)
            .collect()
    };
    let exp = model.default_experiment();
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
         <p>FMI 2.0 Co-Simulation and Model Exchange ({nx} continuous states, {nz} event \
         indicators), generated by clutch-fmu {version}. GUID <code>{guid}</code>.\n\
         Default experiment: 0 to {stop} s, communication step {step} s, tolerance {tol}.</p>\n\
         <p>FMU state: <code>fmi2GetFMUstate</code> and <code>fmi2SetFMUstate</code> copy and \
         restore the whole instance (a restored instance continues bit for bit), and \
         <code>fmi2SerializeFMUstate</code> writes a position-independent, versioned and \
         checksummed form, tied to this GUID, that another process can restore; \
         <code>fmi2DeSerializeFMUstate</code> rejects a damaged or foreign one with a \
         message.</p>\n",
        id = model.identifier(),
        desc = esc(model.description()),
        nx = model.exchange().states.len(),
        nz = model.exchange().event_indicators,
        version = env!("CARGO_PKG_VERSION"),
        guid = model.guid(),
        stop = exp.stop_time,
        step = exp.step_size,
        tol = exp.tolerance,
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
    let locals = by(Causality::Local);
    if !locals.is_empty() {
        out.push_str(
            "<h2>Local variables</h2>\n<p>Computed by the model and readable in both \
             interfaces: the time derivatives of the continuous states that a Model Exchange \
             importer integrates, and the states that are no outputs.</p>\n",
        );
        table(&mut out, &locals, false);
    }
    out.push_str("</body>\n</html>\n");
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    use clutch_fmu::variables::Meta;

    fn variables(names: &[&str]) -> Vec<ScalarVariable<'static>> {
        (0..)
            .zip(names)
            .map(|(vr, name)| ScalarVariable {
                name: (*name).to_owned(),
                value_reference: vr,
                description: "",
                meta: Meta::boolean_parameter(),
                start: Value::Boolean(false),
            })
            .collect()
    }

    #[test]
    fn structured_names_are_one_declared_variable_each() {
        let vars = variables(&[
            "a", "v[1]", "v[2]", "m[1,1]", "m[1,2]", "m[2,1]", "m[2,2]", "b",
        ]);
        let declared = declared(&vars).unwrap();
        let rows: Vec<(&str, Shape, usize)> = declared
            .iter()
            .map(|d| (d.name, d.shape, d.elements.len()))
            .collect();
        assert_eq!(
            rows,
            [
                ("a", Shape::Scalar, 1),
                ("v", Shape::Vector(2), 2),
                ("m", Shape::Matrix(2, 2), 4),
                ("b", Shape::Scalar, 1),
            ]
        );
        assert_eq!(declared_name(&declared[2]), "m[1..2,1..2]");
    }

    #[test]
    fn elements_that_do_not_make_their_shape_are_refused() {
        let err = declared(&variables(&["v[1]", "v[3]"])).err().unwrap();
        for part in ["v has 2 scalar variables", "v[3]", "3 elements"] {
            assert!(err.contains(part), "{part} in {err}");
        }
        let err = declared(&variables(&["v[x]"])).err().unwrap();
        assert!(err.contains("v[x]: not a structured name"), "{err}");
    }
}
