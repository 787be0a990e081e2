//! The backlash model in Model Exchange: the ODE of the motion that Co-Simulation solves
//! exactly, for the importer's solver to integrate (README "Model Exchange").
//!
//! The states are the Dog's shared layout (`phi_R, phi_H, w_R, w_H, E_loss, T`) and, with the
//! conserving port, the linkage position (`x_linkage`). Within a discrete state the shafts
//! obey `J_R dw_R/dt = tau_R - tau`, `J_H dw_H/dt = tau_H + tau` with the contact torque `tau`
//! of the latched regime ([`crate::physics::backlash`]; 0 unless engaged), `E_loss` rises at
//! the contact damping's and the tooth friction's power, and the massless linkage moves at the
//! speed its force balance gives, the tooth friction included while latched
//! ([`crate::physics::linkage`]). The regime boundaries, the teeth's alignment and speed band,
//! the linkage's stops and the overlap are the event indicators
//! ([`DynamicBacklash::indicators_at`]), and the event iteration is the Co-Simulation model's
//! own decision, one part per pass, the contact regime first.
//!
//! The discrete state, the parameters and the held inputs are those of a [`DynamicBacklash`],
//! which the system holds; of its motion it uses the relative state and the energy,
//! refreshed from the importer's states before each decision, and the linkage position, which
//! is the linkage state. The stiff contact (about 7 kHz with the defaults) needs an implicit
//! solver, or explicit steps well below its period.

use crate::instance::Experiment;
use crate::integrator::{Hybrid, Indicators, Rhs, Simulation, StepError, Transition};
use crate::models::running::System;
use crate::models::shared::{HeldInputs, finite};
use crate::physics::backlash::Relative;

use super::super::state::*;
use super::super::{DogVariables, shaft_solver, start_speeds, write_shafts};
use super::{DynamicBacklash, Inputs, Mode, Teeth};

/// The backlash model as a hybrid ODE ([`crate::integrator::Hybrid`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(in crate::models::dog) struct Ode {
    m: DynamicBacklash,
}

/// The backlash model for Model Exchange, at the start, before any decision: the states of
/// [`DynamicBacklash::configure`]'s start.
pub(in crate::models::dog) fn configure(
    v: &DogVariables,
    experiment: &Experiment,
) -> Result<Simulation<Ode, NX>, String> {
    let m = DynamicBacklash::configure(v, experiment)?;
    let (w_r, w_h) = start_speeds(v, false)?;
    let temp = finite("temperature_start", v.temperature_start)?;
    let rtol = experiment.tolerance;
    Ok(Simulation {
        sys: Ode { m },
        t: experiment.start_time,
        x: [0.0, m.dphi(), w_r, w_h, 0.0, temp],
        // The importer integrates; these set the states' nominals.
        solver: shaft_solver(rtol, (w_r, w_h), v, temp),
        settled: None,
    })
}

impl Ode {
    /// The relative state of `x`: in the latched gap while engaged.
    fn relative(&self, x: &[f64; NX]) -> Relative {
        let dphi = x[PHI_H] - x[PHI_R];
        Relative {
            theta: match self.m.mode {
                Mode::Engaged { gap, .. } => dphi - gap,
                _ => dphi,
            },
            w: x[W_H] - x[W_R],
        }
    }

    /// The held model's relative state and energy from `x`, for a decision.
    fn refresh(&mut self, x: &[f64; NX]) {
        self.m.s.rel = self.relative(x);
        self.m.s.e_loss = x[E_LOSS];
    }
}

impl Rhs<NX> for Ode {
    fn derivatives(&self, _t: f64, x: &[f64; NX], dx: &mut [f64; NX]) {
        let c = self.m.contact(self.relative(x), self.m.x_e());
        *dx = self.m.rates(&c, x[W_R], x[W_H]);
    }
}

impl Hybrid<NX> for Ode {
    fn indicators(&self, _t: f64, x: &[f64; NX]) -> Indicators {
        self.m.indicators_at(self.relative(x), self.m.x_e())
    }

    /// The contact regime first, then the rest of the discrete state as Co-Simulation
    /// decides it; a latch or a release under load changes `E_loss` by the energy the teeth
    /// held.
    fn next_mode(&mut self, _t: f64, x: &mut [f64; NX]) -> Result<Option<Transition>, StepError> {
        self.refresh(x);
        let change = self.m.next_regime().or_else(|| self.m.next_change());
        x[E_LOSS] = self.m.s.e_loss;
        Ok(change)
    }

    /// The contact regime of the state, decided from scratch; the rest of the discrete state
    /// stays.
    fn settle(&mut self, _t: f64, x: &mut [f64; NX]) -> Result<&'static str, StepError> {
        self.refresh(x);
        let _ = self.m.next_regime();
        x[E_LOSS] = self.m.s.e_loss;
        Ok(self.m.mode.name())
    }
}

impl HeldInputs<NX> for Ode {
    type Inputs = Inputs;

    fn held(&mut self) -> &mut Inputs {
        &mut self.m.u
    }

    fn x_e(&self, _t: f64) -> f64 {
        self.m.x_e()
    }
}

impl System<NX> for Ode {
    type Vars = DogVariables;
    type Discrete = Teeth;

    fn inputs(v: &DogVariables) -> Inputs {
        Inputs::new(v)
    }

    fn write_outputs(&self, _t: f64, x: &[f64; NX], v: &mut DogVariables) {
        write_shafts(x, v);
        v.E_loss = x[E_LOSS];
        v.T = x[TEMP];
        self.m
            .write_teeth((x[W_R], x[W_H]), self.relative(x), self.m.x_e(), v);
    }

    fn discrete(&self) -> Teeth {
        self.m.teeth()
    }

    fn install(&mut self, teeth: &Teeth, _t: f64) -> Result<(), String> {
        self.m.install_teeth(teeth)
    }

    fn linkage_state(&self, _t: f64) -> f64 {
        self.m.linkage_state()
    }

    fn linkage_rate(&self, _t: f64, x: &[f64; NX]) -> f64 {
        self.m.contact(self.relative(x), self.m.x_e()).v_e
    }

    fn set_linkage_state(&mut self, _t: f64, value: f64) {
        if self.m.p.port.is_some() {
            self.m.link.x_e = value;
        }
    }
}
