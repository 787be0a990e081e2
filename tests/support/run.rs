//! Driving a model directly as the FMU drives it (inputs set at each communication point and
//! held over the step), for the model tests of both clutches. Included by `tests/cone/` and
//! `tests/dog/`.

use clutch_fmu::instance::{Experiment, Model};
use clutch_fmu::integrator::{Event, StepReport};

/// A run sampled at its communication points.
pub struct Run<V> {
    pub samples: Vec<(f64, V)>,
    /// Every discrete change, in order.
    pub all_events: Vec<Event>,
}

impl<V> Run<V> {
    /// The sample at communication point `t`.
    pub fn at(&self, t: f64) -> &V {
        let (_, v) = self
            .samples
            .iter()
            .find(|(s, _)| (s - t).abs() < 1e-9)
            .unwrap_or_else(|| panic!("no sample at t = {t}"));
        v
    }

    pub fn last(&self) -> &V {
        &self.samples.last().expect("samples").1
    }

    /// The events into one of the modes `to`.
    pub fn events_into(&self, to: &[&str]) -> Vec<Event> {
        self.all_events
            .iter()
            .filter(|e| to.contains(&e.transition.to))
            .copied()
            .collect()
    }
}

/// Runs model `M` from `t0` with the communication steps `steps`, calling `inputs` before
/// each step with its start time, as an importer sets inputs at communication points.
pub fn run_from<M: Model>(
    t0: f64,
    mut v: M::Vars,
    steps: &[f64],
    mut inputs: impl FnMut(f64, &mut M::Vars),
) -> Run<M::Vars> {
    let experiment = Experiment {
        start_time: t0,
        ..Experiment::default()
    };
    inputs(t0, &mut v);
    let mut report = StepReport::default();
    let mut model = M::initialize(&v, &experiment, &mut report).expect("valid parameters");
    let mut all_events = report.events().to_vec();
    model.write_outputs(&mut v);
    let mut samples = vec![(t0, v.clone())];
    let mut t = t0;
    for &h in steps {
        inputs(t, &mut v);
        t += h;
        model.do_step(&v, t, &mut report).expect("step succeeds");
        assert_eq!(model.time(), t, "lands exactly on t + H");
        assert!(report.chatter.is_none(), "no chatter guard at t = {t}");
        all_events.extend_from_slice(report.events());
        model.write_outputs(&mut v);
        samples.push((t, v.clone()));
    }
    Run {
        samples,
        all_events,
    }
}

/// Steps of size `h` up to `t_end`, the last one shortened to land on it.
pub fn uniform(h: f64, t_end: f64) -> Vec<f64> {
    let n = (t_end / h + 1e-9).floor() as usize;
    let mut steps = vec![h; n];
    let rest = t_end - n as f64 * h;
    if rest > 1e-12 {
        steps.push(rest);
    }
    steps
}

/// An irregular sequence of steps summing to `t_end`.
pub fn irregular(t_end: f64) -> Vec<f64> {
    let pattern = [0.013, 0.0071, 0.031, 0.0009, 0.0236];
    let mut steps = Vec::new();
    let mut t = 0.0;
    for k in 0.. {
        let h = pattern[k % pattern.len()];
        if t + h >= t_end - 1e-12 {
            steps.push(t_end - t);
            break;
        }
        steps.push(h);
        t += h;
    }
    steps
}

/// What the balances need of one sample: the shaft speeds and angles (base, follower), the
/// external torques on them, and the dissipated energy.
pub struct Shafts {
    pub w: (f64, f64),
    pub phi: (f64, f64),
    pub tau: (f64, f64),
    pub e_loss: f64,
    /// A compliant part holds energy the outputs do not show (teeth in contact): the energy
    /// balance is not checked at this sample.
    pub stores_energy: bool,
}

/// docs/design/cone.md section 8 (docs/design/numerics.md F6) from the outputs: the angular
/// momentum changes by the external impulse only (1e-9 relative), and the kinetic energy by the
/// external work less the dissipated energy (1e-6 relative). Inputs are piecewise constant over the
/// steps, so the impulse and work per step are exact: `tau h` and `tau (phi(t + h) - phi(t))`.
pub fn check_balances<V>(run: &Run<V>, j: (f64, f64), shafts: impl Fn(&V) -> Shafts) {
    let momentum = |s: &Shafts| j.0 * s.w.0 + j.1 * s.w.1;
    let energy = |s: &Shafts| 0.5 * (j.0 * s.w.0 * s.w.0 + j.1 * s.w.1 * s.w.1);
    let first = shafts(&run.samples[0].1);
    let (l0, ke0) = (momentum(&first), energy(&first));
    let (mut impulse, mut work) = (0.0, 0.0);
    for pair in run.samples.windows(2) {
        let ((t0, a), (t1, b)) = (&pair[0], &pair[1]);
        let (a, b) = (shafts(a), shafts(b));
        // The inputs of the step are those set at its start, recorded in the end sample.
        impulse += (b.tau.0 + b.tau.1) * (t1 - t0);
        work += b.tau.0 * (b.phi.0 - a.phi.0) + b.tau.1 * (b.phi.1 - a.phi.1);
        let dl = momentum(&b) - l0 - impulse;
        let scale_l = l0.abs().max(impulse.abs()).max(1e-3);
        assert!(dl.abs() <= 1e-9 * scale_l, "momentum off by {dl} at {t1}");
        if b.stores_energy {
            continue;
        }
        let de = energy(&b) - ke0 - (work - b.e_loss);
        let scale_e = ke0.max(work.abs()).max(b.e_loss).max(1e-3);
        assert!(de.abs() <= 1e-6 * scale_e, "energy off by {de} at {t1}");
    }
}
