//! Reference results inside each FMU, as the FMI layered standard for references
//! (`org.fmi-standard.fmi-ls-ref`, version 1.0.0-alpha.1) lays them out and the Modelica
//! Association's Reference-FMUs ship them: `extra/org.fmi-standard.fmi-ls-ref/` holds the
//! manifest `fmi-ls-manifest.xml`, which names `<id>_out.csv` with the role `result`, the
//! outputs of the default experiment at every communication point. Any importer can run the
//! default experiment and check itself against it.
//!
//! The result is the registered model's instance run in this process through the calls an
//! importer makes ([`Component`], the same calls the C boundary forwards), with no inputs set,
//! so an importer that drives the FMU as the standard says reproduces it exactly; the Python
//! tests check that fmpy does, and that the result is right (the Cone's lock from its closed
//! form).

use std::cell::RefCell;
use std::ffi::{CStr, CString};
use std::fmt::Write;
use std::rc::Rc;

use clutch_fmu::instance::lifecycle::{Function, Interface};
use clutch_fmu::instance::{Component, Outcome};
use clutch_fmu::logging::{Logger, Sink};
use clutch_fmu::models::Registered;
use clutch_fmu::variables::{BaseType, Causality, ScalarVariable, Value};

/// The folder of the layered standard inside the FMU.
pub const FOLDER: &str = "extra/org.fmi-standard.fmi-ls-ref";

/// The result file's name, beside the manifest.
pub fn result_name(id: &str) -> String {
    format!("{id}_out.csv")
}

/// An instance of one model, with what it logged kept for the message of a failed call.
struct Run {
    id: &'static str,
    fmu: Box<dyn Component>,
    messages: Rc<RefCell<Vec<String>>>,
}

impl Run {
    fn new(model: &dyn Registered) -> Run {
        let id = model.identifier();
        let messages = Rc::new(RefCell::new(Vec::new()));
        let kept = Rc::clone(&messages);
        let sink: Sink = Rc::new(move |_: &CStr, _, _, text: &CStr| {
            kept.borrow_mut().push(text.to_string_lossy().into_owned());
        });
        // A modelIdentifier is a C name: it holds no NUL.
        let name = CString::new(format!("{id} reference")).unwrap_or_default();
        // Logging off: only errors and warnings reach the sink.
        let fmu = model.instantiate(
            Interface::CoSimulation,
            Logger::new(Some(sink), name, false),
        );
        Run { id, fmu, messages }
    }

    /// `function` as the C boundary calls it: the state check, then the call. A failure names
    /// the model, the function and what the instance logged.
    fn call(
        &mut self,
        function: Function,
        body: impl FnOnce(&mut dyn Component) -> Outcome,
    ) -> Result<(), String> {
        let outcome = match self.fmu.enter(function) {
            Ok(()) => body(self.fmu.as_mut()),
            Err(status) => Err(status),
        };
        outcome.map(|_| ()).map_err(|status| {
            format!(
                "the default experiment of {}: {} returned {status:?}: {}",
                self.id,
                function.name(),
                self.messages.borrow().join("; ")
            )
        })
    }

    /// The value of each of `outputs`, read with the getter of its base type.
    fn read(&mut self, outputs: &[ScalarVariable]) -> Result<Vec<Value>, String> {
        let mut row = Vec::with_capacity(outputs.len());
        for v in outputs {
            let getter = match v.meta.kind.base_type() {
                BaseType::Real => Function::GetReal,
                BaseType::Integer => Function::GetInteger,
                BaseType::Boolean => Function::GetBoolean,
                BaseType::String => Function::GetString,
            };
            let mut value = None;
            self.call(getter, |fmu| {
                fmu.get(getter, &[v.value_reference], &mut |_, x| value = Some(x))
            })?;
            row.push(value.ok_or_else(|| {
                format!(
                    "the default experiment of {}: {} gave no value for {}",
                    self.id,
                    getter.name(),
                    v.name
                )
            })?);
        }
        Ok(row)
    }
}

/// `<id>_out.csv`: `time` and every output of `model`, one row per communication point of the
/// default experiment. Reals in their shortest round-trip form, Booleans as 0 and 1.
///
/// The instance is driven as fmpy drives it: communication point `k` at `start + k h`, each
/// step from the last point to the next (so every step ends exactly on a point; `t + h`
/// summed would drift from it by round-off).
pub fn default_result(model: &dyn Registered) -> Result<String, String> {
    let exp = model.default_experiment();
    let outputs: Vec<ScalarVariable> = model
        .variables()
        .into_iter()
        .filter(|v| v.meta.causality == Causality::Output)
        .collect();
    let mut run = Run::new(model);
    run.call(Function::SetupExperiment, |fmu| {
        fmu.setup_experiment(Some(exp.tolerance), exp.start_time, Some(exp.stop_time))
    })?;
    run.call(Function::EnterInitializationMode, |fmu| {
        fmu.enter_initialization_mode()
    })?;
    run.call(Function::ExitInitializationMode, |fmu| {
        fmu.exit_initialization_mode()
    })?;
    let mut csv = String::from("time");
    for v in &outputs {
        let _ = write!(csv, ",{}", v.name);
    }
    let point = |k: usize| exp.start_time + k as f64 * exp.step_size;
    let steps = ((exp.stop_time - exp.start_time) / exp.step_size).round() as usize;
    for k in 0..=steps {
        if k > 0 {
            let (t, next) = (point(k - 1), point(k));
            run.call(Function::DoStep, |fmu| fmu.do_step(t, next - t))?;
        }
        let _ = write!(csv, "\n{:?}", point(k));
        for value in run.read(&outputs)? {
            let _ = match value {
                Value::Real(x) => write!(csv, ",{x:?}"),
                Value::Integer(x) => write!(csv, ",{x}"),
                Value::Boolean(x) => write!(csv, ",{}", u8::from(x)),
            };
        }
    }
    run.call(Function::Terminate, |fmu| fmu.terminate())?;
    csv.push('\n');
    Ok(csv)
}

/// `fmi-ls-manifest.xml`, naming the result of the default experiment.
pub fn manifest(model: &dyn Registered) -> String {
    let exp = model.default_experiment();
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
        source = result_name(model.identifier()),
        start = exp.start_time,
        stop = exp.stop_time,
        step = exp.step_size,
        tol = exp.tolerance,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    use clutch_fmu::models::MODELS;

    #[test]
    fn a_failed_call_names_the_model_the_function_and_what_the_instance_logged() {
        for model in MODELS {
            let mut run = Run::new(model);
            // Before initialization: the state check refuses it.
            let err = run
                .call(Function::DoStep, |fmu| fmu.do_step(0.0, 0.1))
                .unwrap_err();
            let id = model.identifier();
            for part in [
                &format!("default experiment of {id}"),
                "fmi2DoStep returned Error",
                "illegal call in state",
            ] {
                assert!(err.contains(part), "{part} in {err}");
            }
        }
    }
}
