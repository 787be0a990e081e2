//! Running a model for the documentation plots: as the FMU runs it, inputs set at each
//! communication point and held over the step.

use clutch_fmu::instance::{Experiment, Model};
use clutch_fmu::integrator::StepReport;

/// Samples `(t, variables)` at the communication points.
pub type Rows<V> = Vec<(f64, V)>;

/// Simulates `v` from 0 to `t_end` in steps of `h`, calling `inputs` at each communication
/// point before the step.
pub fn simulate<M: Model>(
    mut v: M::Vars,
    h: f64,
    t_end: f64,
    mut inputs: impl FnMut(f64, &mut M::Vars),
) -> Result<Rows<M::Vars>, String> {
    let experiment = Experiment {
        stop_time: Some(t_end),
        ..Experiment::default()
    };
    inputs(0.0, &mut v);
    let mut model = M::initialize(&v, &experiment, &mut StepReport::default())?;
    model.write_outputs(&mut v);
    let mut rows = vec![(0.0, v.clone())];
    let mut report = StepReport::default();
    let steps = (t_end / h).round() as usize;
    for k in 1..=steps {
        let t = k as f64 * h;
        inputs(rows[k - 1].0, &mut v);
        model.do_step(&v, t, &mut report)?;
        model.write_outputs(&mut v);
        rows.push((t, v.clone()));
    }
    Ok(rows)
}

/// One output over time.
pub fn series<V>(rows: &Rows<V>, f: impl Fn(&V) -> f64) -> Vec<(f64, f64)> {
    rows.iter().map(|(t, v)| (*t, f(v))).collect()
}

/// A Boolean as 0 or 1 for a plot.
pub fn flag(b: bool) -> f64 {
    f64::from(u8::from(b))
}
