//! A model that panics on demand, to prove the panic boundary of `crate::fmi` on a built
//! library (a panic cannot be provoked through the real models). It is the Cone in every
//! respect, GUID and variables included, except that a step with `tau_B = 13` panics inside
//! the model.
//!
//! Compiled into the unit tests and into libraries built with the `panic-test` feature, where
//! it takes the Cone's place in [`super::instantiate`]. Such a library is for tests only
//! (`scripts/build --panic-test`); the packed FMUs never hold one.

use super::PANIC_TEST_MESSAGE;
use super::cone::{Cone, ConeVariables};
use crate::instance::Running;
use crate::instance::{Experiment, Model};
use crate::integrator::StepReport;
use crate::model_description::Description;

/// The input value of `tau_B` that makes a step panic.
pub const TRIGGER: f64 = 13.0;

/// The Cone, but a step with `tau_B = TRIGGER` panics inside the model.
#[derive(Clone)]
pub struct Panicky(Cone);

impl Model for Panicky {
    type Vars = ConeVariables;
    fn description() -> &'static Description<ConeVariables> {
        Cone::description()
    }
    fn configure(v: &ConeVariables, e: &Experiment) -> Result<Panicky, String> {
        Cone::configure(v, e).map(Panicky)
    }
    fn retune(&mut self, v: &ConeVariables) -> Result<(), String> {
        self.0.retune(v)
    }
    fn running(&self) -> &dyn Running<ConeVariables> {
        self.0.running()
    }
    fn running_mut(&mut self) -> &mut dyn Running<ConeVariables> {
        self.0.running_mut()
    }
    fn do_step(&mut self, v: &ConeVariables, t_end: f64, r: &mut StepReport) -> Result<(), String> {
        assert!(v.tau_B != TRIGGER, "{PANIC_TEST_MESSAGE}");
        self.0.do_step(v, t_end, r)
    }
}
