//! Reference results inside each FMU, as the FMI layered standard for references
//! (`org.fmi-standard.fmi-ls-ref`, version 1.0.0-alpha.1) lays them out and the Modelica
//! Association's Reference-FMUs ship them: `extra/org.fmi-standard.fmi-ls-ref/` holds the
//! manifest `fmi-ls-manifest.xml`, which names `<id>_out.csv` with the role `result`, the
//! outputs of the default experiment at every communication point. Any importer can run the
//! default experiment and check itself against it.
//!
//! The result is the model run in this process as the FMU runs it (no inputs set), so an
//! importer that drives the FMU as the standard says reproduces it exactly; the Python tests
//! check that fmpy does, and that the result is right (the Cone's lock from its closed form).

use std::fmt::Write;

use clutch_fmu::instance::Model;
use clutch_fmu::variables::{Causality, Slot};

use crate::runs;

/// The folder of the layered standard inside the FMU.
pub const FOLDER: &str = "extra/org.fmi-standard.fmi-ls-ref";

/// The result file's name, beside the manifest.
pub fn result_name(id: &str) -> String {
    format!("{id}_out.csv")
}

/// `<id>_out.csv`: `time` and every output of `M`, one row per communication point of the
/// default experiment. Reals in their shortest round-trip form, Booleans as 0 and 1.
pub fn default_result<M: Model>() -> Result<String, String> {
    let d = M::description();
    let exp = d.info.default_experiment;
    let rows = runs::simulate::<M>(M::Vars::default(), exp.step_size, exp.stop_time, |_, _| {})?;
    let outputs: Vec<_> = d.table.fields_of(Causality::Output).collect();
    let mut csv = String::from("time");
    for f in &outputs {
        let _ = write!(csv, ",{}", f.name);
    }
    for (t, v) in &rows {
        let _ = write!(csv, "\n{t:?}");
        for f in &outputs {
            // Outputs are scalars: the first (only) element of the slot.
            let _ = match (f.slot)(v) {
                Slot::Real(x) => write!(csv, ",{:?}", x[0]),
                Slot::Integer(x) => write!(csv, ",{}", x[0]),
                Slot::Boolean(x) => write!(csv, ",{}", u8::from(x[0])),
            };
        }
    }
    csv.push('\n');
    Ok(csv)
}

/// `fmi-ls-manifest.xml`, naming the result of the default experiment.
pub fn manifest<M: Model>() -> String {
    let info = M::description().info;
    let exp = info.default_experiment;
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiReferences
    xmlns:fmi-ls="http://fmi-standard.org/fmi-ls-manifest"
    fmi-ls:fmi-ls-name="org.fmi-standard.fmi-ls-ref"
    fmi-ls:fmi-ls-version="1.0.0-alpha.1"
    fmi-ls:fmi-ls-description="Layered Standard providing information on related files included in an FMU.">
    <Related type="text/csv" source="{source}" role="result" description="Outputs of the default experiment ({start} to {stop} s, communication step {step} s, tolerance {tol}, no inputs set) at every communication point"/>
</fmiReferences>
"#,
        source = result_name(info.identifier),
        start = exp.start_time,
        stop = exp.stop_time,
        step = exp.step_size,
        tol = exp.tolerance,
    )
}
