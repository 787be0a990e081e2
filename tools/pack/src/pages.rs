//! What each model's documentation page holds of its own, found by modelIdentifier in one
//! table, [`ENTRIES`].
//!
//! Every registered model (`clutch_fmu::models::MODELS`) gets, with no entry: its FMU with the
//! model description and binaries, the reference result of its default experiment
//! ([`crate::reference`]), and a page ([`crate::doc`]) with its description, GUID, default
//! experiment, FMU state, binaries, its scenarios of `scenarios/` ([`crate::scenarios`]) and
//! the tables of its inputs, outputs and parameters, plus a line that points to the reference
//! result ([`generic`]). An entry adds what only a person can write: an HTML fragment
//! (`<id>.html` beside this file: what the model is, its equations in brief) and the plots of
//! its runs (a module `<id>_runs` whose `plots()` simulates them).

use clutch_fmu::models::Registered;

use crate::{cone_runs, dog_runs, reference};

/// Documentation plots: (caption, SVG).
pub type Plots = Vec<(&'static str, String)>;

/// A model's own part of its page, placed after the page's header.
pub struct Content {
    pub body: String,
    pub plots: Plots,
}

/// The hand-written content of one model.
struct Entry {
    body: &'static str,
    plots: fn() -> Result<Plots, String>,
}

/// The models with content of their own, by modelIdentifier.
const ENTRIES: [(&str, Entry); 2] = [
    (
        "Cone",
        Entry {
            body: include_str!("cone.html"),
            plots: cone_runs::plots,
        },
    ),
    (
        "Dog",
        Entry {
            body: include_str!("dog.html"),
            plots: dog_runs::plots,
        },
    ),
];

fn entry(id: &str) -> Option<&'static Entry> {
    ENTRIES.iter().find(|(key, _)| *key == id).map(|(_, e)| e)
}

/// The content of `model`'s page: its entry's, with its runs simulated, or [`generic`].
pub fn content(model: &dyn Registered) -> Result<Content, String> {
    match entry(model.identifier()) {
        Some(e) => Ok(Content {
            body: e.body.to_owned(),
            plots: (e.plots)()?,
        }),
        None => Ok(generic(model)),
    }
}

/// The content of a model without an entry: where its default run is, as numbers (a plot
/// would need someone to choose the outputs and scales worth showing).
fn generic(model: &dyn Registered) -> Content {
    Content {
        body: format!(
            "<p>The outputs of the default experiment at every communication point are in \
             <code>{}/{}</code> inside this FMU.</p>\n",
            reference::FOLDER,
            reference::result_name(model.identifier())
        ),
        plots: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use clutch_fmu::models::{self, MODELS};

    use crate::doc;

    #[test]
    fn every_entry_is_a_registered_model() {
        for (id, _) in &ENTRIES {
            assert!(models::find(id).is_some(), "{id} is not in MODELS");
        }
    }

    /// A model without an entry still has a whole page: the registered models paged as if
    /// they had none.
    #[test]
    fn a_model_without_an_entry_gets_the_generic_page() {
        for model in MODELS {
            let id = model.identifier();
            let content = generic(model);
            assert!(content.plots.is_empty());
            let page = doc::page(
                model,
                &content.body,
                &content.plots,
                "",
                &[("linux64", "x")],
            )
            .unwrap_or_else(|e| panic!("{id}: {e}"));
            for part in [
                format!("<h1>{id}.fmu</h1>"),
                doc::esc(model.description()),
                model.guid().to_owned(),
                format!("{}/{id}_out.csv", reference::FOLDER),
                "<h2>Inputs</h2>".into(),
                "<h2>Outputs</h2>".into(),
                "<h2>Parameters</h2>".into(),
            ] {
                assert!(page.contains(&part), "{id}: {part}");
            }
            for v in model.variables() {
                let name = v.name.split('[').next().unwrap_or_default();
                assert!(page.contains(&format!("<code>{name}")), "{id}: {name}");
            }
            if let Some(e) = entry(id) {
                assert!(!page.contains(e.body), "{id}: its entry's body");
            }
        }
    }
}
