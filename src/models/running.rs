//! The plumbing every model shares behind [`crate::instance::Model`]: a running model
//! ([`Running`]) starts, steps, writes its outputs and counts its integrator steps. The models
//! integrated by Dormand-Prince are a [`Simulation`] of their hybrid system, which supplies only
//! what is its own ([`System`]: its held inputs, its start, its outputs); the Dog's backlash
//! model, solved exactly by its own event loop, implements [`Running`] itself.

use crate::integrator::{self, Simulation, StepReport};

use super::shared::HeldInputs;

/// A model from its start on: what the instance calls between communication points.
pub trait Running<V> {
    /// Decides the discrete state at the start time of a model just configured
    /// ([`crate::instance::Model::configure`]); the changes are recorded in `report` (for
    /// `logEvents`).
    fn start(&mut self, v: &V, report: &mut StepReport) -> Result<(), String>;
    /// Advances to `t_end` with the inputs in `v` held constant.
    fn do_step(&mut self, v: &V, t_end: f64, report: &mut StepReport) -> Result<(), String>;
    /// The model's time.
    fn time(&self) -> f64;
    /// Writes every output into `v`.
    fn write_outputs(&self, v: &mut V);
    /// Integrator statistics (accepted, rejected steps) for `logAll`.
    fn statistics(&self) -> (u64, u64);
}

/// What a hybrid system integrated by Dormand-Prince supplies to run as a model.
pub trait System<const N: usize>: HeldInputs<N> {
    /// The model's variables.
    type Vars;
    /// The inputs of a step, from the variables.
    fn inputs(v: &Self::Vars) -> Self::Inputs;
    /// Decides, silently, the parts of the discrete state at the start time that the logged
    /// event iteration does not (nothing by default).
    fn prepare(&mut self, t: f64, x: &[f64; N], v: &Self::Vars) -> Result<(), String> {
        let _ = (t, x, v);
        Ok(())
    }
    /// Writes every output at `(t, x)` into `v`.
    fn write_outputs(&self, t: f64, x: &[f64; N], v: &mut Self::Vars);
}

impl<S: System<N>, const N: usize> Running<S::Vars> for Simulation<S, N> {
    /// The silent decisions of [`System::prepare`], then the logged mode decision
    /// ([`integrator::decide_mode`]).
    fn start(&mut self, v: &S::Vars, report: &mut StepReport) -> Result<(), String> {
        self.sys.prepare(self.t, &self.x, v)?;
        report.clear();
        integrator::decide_mode(&mut self.sys, self.t, &mut self.x, report)
            .map_err(|e| e.message)?;
        Ok(())
    }

    /// Integrates to `t_end` ([`integrator::advance`]). New inputs change the right-hand side:
    /// the integrator's stored derivative is stale, and the linkage's trajectory starts anew
    /// from where the old one has taken it.
    fn do_step(&mut self, v: &S::Vars, t_end: f64, report: &mut StepReport) -> Result<(), String> {
        let u = S::inputs(v);
        if *self.sys.held() != u {
            let x_e = self.sys.x_e(self.t);
            *self.sys.held() = u;
            self.sys.restart_linkage(self.t, x_e);
            self.solver.restart();
        }
        integrator::advance(
            &mut self.sys,
            &mut self.solver,
            &mut self.t,
            &mut self.x,
            t_end,
            report,
        )
        .map_err(|e| e.message)
    }

    fn time(&self) -> f64 {
        self.t
    }

    fn write_outputs(&self, v: &mut S::Vars) {
        self.sys.write_outputs(self.t, &self.x, v);
    }

    fn statistics(&self) -> (u64, u64) {
        (self.solver.accepted, self.solver.rejected)
    }
}
