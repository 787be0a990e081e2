//! The Cone Clutch model at the Rust level, driven directly as the FMU drives it, at several
//! communication step sizes: the acceptance cases of docs/design/numerics.md and the closed forms
//! of each configuration. `tests/python/` runs the same kinds of cases through the packed FMU.
//!
//! One module per configuration kind; this file holds the run harness they share.

// Expected values may use the platform's libm (.clippy.toml asks the library for libm::).
#![allow(clippy::disallowed_methods)]

mod engagement;
mod linkage;
mod tables;
mod thermal;
mod validation;

#[path = "../support/run.rs"]
mod support;

use clutch_fmu::instance::{Experiment, Model};
use clutch_fmu::integrator::{Event, StepReport};
use clutch_fmu::models::cone::{Cone, ConeVariables};
use support::uniform;

/// Geometry of the acceptance cases: r_eff = 1 m, so torques equal mu * N.
fn unit_radius(v: &mut ConeVariables) {
    v.alpha = std::f64::consts::FRAC_PI_2;
    v.d_i = 0.0;
    v.d_o = 3.0;
}

/// F1 parameters (docs/design/numerics.md).
fn f1() -> ConeVariables {
    let mut v = ConeVariables::default();
    unit_radius(&mut v);
    v.J_B = 0.05;
    v.J_F = 0.2;
    v.w_B_start = 100.0;
    v.w_F_start = 0.0;
    v.tau_B = 5.0;
    v.tau_F = -2.0;
    v.N = 100.0;
    v.mu_kinetic = 0.2;
    v.mu_static = 0.25;
    v
}

/// F5 parameters (docs/design/numerics.md): F1's inertias and geometry, reversal without dwell.
fn f5() -> ConeVariables {
    let mut v = f1();
    v.w_B_start = 10.0;
    v.tau_B = -50.0;
    v.tau_F = 0.0;
    v.mu_kinetic = 0.05;
    v.mu_static = 0.06;
    v
}

/// A Cone run (samples and every discrete change), with its friction mode changes (lock,
/// unlock, reversal) picked out.
struct Run {
    events: Vec<Event>,
    run: support::Run<ConeVariables>,
}

impl std::ops::Deref for Run {
    type Target = support::Run<ConeVariables>;

    fn deref(&self) -> &Self::Target {
        &self.run
    }
}

/// Runs from 0 with steps `steps`, calling `inputs` before each step with its start time.
fn run_with(v: ConeVariables, steps: &[f64], inputs: impl FnMut(f64, &mut ConeVariables)) -> Run {
    run_from(0.0, v, steps, inputs)
}

/// As [`run_with`], starting at `t0`.
fn run_from(
    t0: f64,
    v: ConeVariables,
    steps: &[f64],
    inputs: impl FnMut(f64, &mut ConeVariables),
) -> Run {
    let run = support::run_from::<Cone>(t0, v, steps, inputs);
    Run {
        events: run.events_into(&["Slipping-", "Locked", "Slipping+"]),
        run,
    }
}

/// Step sizes of the step-size independence checks: regular ones, and one that does not
/// divide the event times.
const STEP_SIZES: [f64; 4] = [1e-4, 1e-3, 1e-2, 0.03];

fn run(v: ConeVariables, h: f64, t_end: f64) -> Run {
    run_with(v, &uniform(h, t_end), |_, _| {})
}

/// An irregular sequence of steps summing to 1 s.
fn irregular() -> Vec<f64> {
    support::irregular(1.0)
}

/// F6: momentum and energy balances from the outputs (`support::check_balances`).
fn check_invariants(v: ConeVariables, steps: &[f64], inputs: impl FnMut(f64, &mut ConeVariables)) {
    let r = run_with(v.clone(), steps, inputs);
    support::check_balances(&r, (v.J_B, v.J_F), |s| support::Shafts {
        w: (s.w_B, s.w_F),
        phi: (s.phi_B, s.phi_F),
        tau: (s.tau_B, s.tau_F),
        e_loss: s.E_loss,
        stores_energy: false,
    });
}

/// The message `fmi2ExitInitializationMode` would log for parameters `v`.
fn rejection(v: &ConeVariables) -> String {
    match Cone::initialize(v, &Experiment::default(), &mut StepReport::default()) {
        Ok(_) => panic!("parameters accepted"),
        Err(message) => message,
    }
}

/// Enumeration values of docs/design/interface.md (item 1 first).
mod item {
    pub const VELOCITY: i32 = 2;
    pub const TEMPERATURE: i32 = 3;
    pub const TEMPERATURE_VELOCITY: i32 = 4;
    pub const SMOOTH: i32 = 2;
    pub const NEAREST: i32 = 2;
    pub const ERROR: i32 = 3;
    pub const CONSERVING_PORT: i32 = 2;
    pub const NEGATIVE: i32 = 2;
    pub const LOCKED: i32 = 2;
}
