//! The Dog Clutch model at the Rust level, driven directly as the FMU drives it, at several
//! communication step sizes: the closed forms of each torque transmission model.
//! `tests/python/test_dog_acceptance.py` runs cases through the packed FMU.

// Expected values may use the platform's libm (.clippy.toml asks the library for libm::).
#![allow(clippy::disallowed_methods)]

mod approximation;
mod backlash;
mod backlash_law;
mod backlash_port;
mod modal;
mod two_mode;
mod validation;

#[path = "../support/run.rs"]
mod support;

use clutch_fmu::instance::{Experiment, Model};
use clutch_fmu::integrator::StepReport;
use clutch_fmu::models::dog::{Dog, DogVariables};
use support::{Run, uniform};

/// Runs from 0 with steps `steps`, calling `inputs` before each step with its start time.
fn run_with(
    v: DogVariables,
    steps: &[f64],
    inputs: impl FnMut(f64, &mut DogVariables),
) -> Run<DogVariables> {
    support::run_from::<Dog>(0.0, v, steps, inputs)
}

fn run(v: DogVariables, h: f64, t_end: f64) -> Run<DogVariables> {
    run_with(v, &uniform(h, t_end), |_, _| {})
}

/// Momentum and energy balances of a run (docs/design/cone.md section 8 carried over). The energy
/// balance is skipped where the backlash model's teeth are in contact (mode 3): their spring then
/// holds `k eps^2 / 2`, which the outputs do not show.
fn check_balances(v: &DogVariables, r: &Run<DogVariables>) {
    support::check_balances(r, (v.J_R, v.J_H), |s| support::Shafts {
        w: (s.w_R, s.w_H),
        phi: (s.phi_R, s.phi_H),
        tau: (s.tau_R, s.tau_H),
        e_loss: s.E_loss,
        stores_energy: s.torque_transmission_model == item::BACKLASH && s.mode == 3,
    });
}

/// The message `fmi2ExitInitializationMode` would log for parameters `v`.
fn rejection(v: &DogVariables) -> String {
    match Dog::initialize(v, &Experiment::default(), &mut StepReport::default()) {
        Ok(_) => panic!("parameters accepted"),
        Err(message) => message,
    }
}

/// Enumeration values of docs/design/interface.md (item 1 first).
mod item {
    pub const FRICTION_APPROXIMATION: i32 = 2;
    pub const BACKLASH: i32 = 3;
    pub const MODAL: i32 = 4;
    pub const PHYSICAL_SIGNAL_TWO_MODE: i32 = 2;
    pub const CONSERVING_PORT: i32 = 2;
    pub const LOCKED: i32 = 2;
}
