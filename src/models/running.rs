//! The plumbing every model shares behind [`crate::instance::Model`]: a running model
//! ([`Running`], declared by the instance that calls it) starts, steps, writes its outputs, counts its integrator steps, and saves and
//! installs its dynamic state. The models integrated by Dormand-Prince are a [`Simulation`] of
//! their hybrid system, which supplies only what is its own ([`System`]: its held inputs, its
//! start, its outputs, its discrete state); the Dog's backlash model, solved exactly by its own
//! event loop, implements [`Running`] itself in Co-Simulation, and is a [`Simulation`] of its
//! ODE in Model Exchange (`models::dog::backlash::ode`).
//!
//! # The dynamic state
//! A serialized FMU state holds the variables and the dynamic state only
//! (`instance::snapshot`): time, continuous state, discrete state, the inputs held over the
//! last step, where the linkage's exact trajectory started, and the integrator's memory, which
//! is all a model needs to continue bit for bit. Everything that follows from the parameters
//! is rebuilt by the checks of initialization ([`crate::instance::Model::configure`]), and the
//! dynamic state is installed on it only after it has been checked against that configuration
//! (every index within its range for these tables, stops and modes, every time and state
//! finite): a state forged with a valid checksum is rejected with a message, never run.

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_with::serde_as;

use crate::integrator::dopri5::Memory;
use crate::integrator::{self, Simulation, StepReport};
use crate::physics::linkage::{Linkage, Touching, Trajectory};
use crate::physics::table::Axis;
use crate::variables::Num;

use super::shared::{HeldInputs, finite};
use crate::instance::{Exchange, Running};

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
    /// The system's own part of the dynamic state: the held inputs, the discrete state and
    /// where the linkage's trajectory started.
    type Discrete: Serialize + DeserializeOwned;
    fn discrete(&self) -> Self::Discrete;
    /// Takes `discrete` over after checking it against the system's parameters; `t` is the
    /// time of the state it belongs to.
    fn install(&mut self, discrete: &Self::Discrete, t: f64) -> Result<(), String>;
    /// Model Exchange: the shift linkage's position is one more continuous state, after the
    /// integrator's `N`, in the coordinates of its variable; 0, and constant, where the
    /// configuration has no linkage moving by its own dynamics (the default). In Co-Simulation
    /// the linkage follows its exact trajectory instead.
    fn linkage_state(&self, t: f64) -> f64 {
        let _ = t;
        0.0
    }
    /// The linkage state's rate at `(t, x)` (the linkage speed).
    fn linkage_rate(&self, t: f64, x: &[f64; N]) -> f64 {
        let _ = (t, x);
        0.0
    }
    /// The importer's value of the linkage state at `t`: its trajectory starts there (nothing
    /// without a linkage).
    fn set_linkage_state(&mut self, t: f64, value: f64) {
        let _ = (t, value);
    }
}

/// The scale of a linkage position (its nominal in Model Exchange): a millimetre, the order
/// of a clutch's axial travel.
const LINKAGE_NOMINAL: f64 = 1e-3;

/// The dynamic state of a [`Simulation`]: time, continuous state, the integrator's memory and
/// the system's own part.
#[serde_as]
#[derive(Serialize, Deserialize)]
struct Saved<D, const N: usize> {
    t: f64,
    #[serde_as(as = "[_; N]")]
    x: [f64; N],
    solver: Memory<N>,
    sys: D,
}

impl<S: System<N> + Clone, const N: usize> Running<S::Vars> for Simulation<S, N> {
    /// The silent decisions of [`System::prepare`], then the logged mode decision
    /// ([`integrator::decide_mode`]).
    fn start(&mut self, v: &S::Vars, report: &mut StepReport) -> Result<(), String> {
        self.sys.prepare(self.t, &self.x, v)?;
        self.settled = None;
        report.clear();
        integrator::decide_mode(&mut self.sys, self.t, &mut self.x, report)
            .map_err(|e| e.message)?;
        Ok(())
    }

    /// Integrates to `t_end` ([`integrator::advance`]). New inputs change the right-hand side:
    /// the integrator's stored derivative is stale, and the linkage's trajectory starts anew
    /// from where the old one has taken it.
    fn do_step(&mut self, v: &S::Vars, t_end: f64, report: &mut StepReport) -> Result<(), String> {
        self.hold(S::inputs(v));
        integrator::advance(
            &mut self.sys,
            &mut self.solver,
            (&mut self.t, &mut self.x),
            t_end,
            report,
            &mut self.settled,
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

    fn save(&self) -> Result<Vec<u8>, String> {
        encode(&Saved {
            t: self.t,
            x: self.x,
            solver: self.solver.memory(),
            sys: self.sys.discrete(),
        })
    }

    fn install(&mut self, state: &[u8]) -> Result<(), String> {
        let saved: Saved<S::Discrete, N> = decode(state)?;
        finite("t", saved.t)?;
        for (i, &x) in saved.x.iter().enumerate() {
            finite(&format!("x[{i}]"), x)?;
        }
        self.solver.install(&saved.solver)?;
        self.sys.install(&saved.sys, saved.t)?;
        (self.t, self.x) = (saved.t, saved.x);
        self.settled = None;
        Ok(())
    }

    fn exchange(&mut self) -> Option<&mut dyn Exchange<S::Vars>> {
        Some(self)
    }
}

impl<S: System<N> + Clone, const N: usize> Simulation<S, N> {
    /// Holds inputs `u` from now on. New inputs change the right-hand side: the integrator's
    /// stored derivative is stale, and the linkage's trajectory starts anew from where the
    /// old one has taken it.
    #[inline]
    fn hold(&mut self, u: S::Inputs) {
        if *self.sys.held() != u {
            let x_e = self.sys.x_e(self.t);
            *self.sys.held() = u;
            self.sys.restart_linkage(self.t, x_e);
            self.restart();
        }
    }
}

/// Model Exchange: the importer's solver integrates the same right-hand side, the same
/// indicators tell it where the mode must be decided anew, and the event iteration of
/// Co-Simulation decides it.
impl<S: System<N> + Clone, const N: usize> Exchange<S::Vars> for Simulation<S, N> {
    fn take_inputs(&mut self, v: &S::Vars) {
        self.hold(S::inputs(v));
    }

    /// The importer's solver may go back in time (a rejected step, a root search): the
    /// linkage's trajectory restarts where it is (its position is a state the importer sets
    /// next), so that it never starts after the time.
    fn set_time(&mut self, t: f64) {
        let x_e = self.sys.x_e(self.t);
        self.t = t;
        self.sys.restart_linkage(t, x_e);
        self.settled = None;
    }

    fn states(&self, x: &mut [f64]) {
        x[..N].copy_from_slice(&self.x);
        x[N] = self.sys.linkage_state(self.t);
    }

    /// The linkage position set starts its trajectory there (at rest where there is no
    /// linkage), so that the right-hand side and the indicators see it at the time set.
    fn set_states(&mut self, x: &[f64]) {
        self.x.copy_from_slice(&x[..N]);
        self.sys.set_linkage_state(self.t, x[N]);
        self.settled = None;
    }

    fn derivatives(&self, dx: &mut [f64]) {
        let (integrated, linkage) = dx.split_at_mut(N);
        let integrated = integrated
            .try_into()
            .expect("N of the description's states first");
        self.sys.derivatives(self.t, &self.x, integrated);
        linkage[0] = self.sys.linkage_rate(self.t, &self.x);
    }

    /// Ours hold while non-negative and signal an event once negative
    /// ([`crate::integrator::Hybrid`]); FMI's domains are `> 0` and `<= 0`, so an indicator at
    /// exactly zero, which still holds, is reported as the smallest positive number: the
    /// domain changes exactly when ours does.
    fn indicators(&self, z: &mut [f64]) {
        let g = self.sys.indicators(self.t, &self.x);
        z.fill(1.0);
        for (z, &g) in z.iter_mut().zip(&g.values[..g.len]) {
            *z = if g == 0.0 { f64::MIN_POSITIVE } else { g };
        }
    }

    /// The scales of the integrator's own error weights (absolute tolerance over relative
    /// tolerance: speeds, energy, temperature); 1 for the angles, which it leaves out;
    /// `LINKAGE_NOMINAL` (1 mm) for the linkage.
    fn nominals(&self, out: &mut [f64]) {
        for (out, &atol) in out.iter_mut().zip(&self.solver.atol) {
            *out = if atol > 0.0 {
                atol / self.solver.rtol
            } else {
                1.0
            };
        }
        out[N] = LINKAGE_NOMINAL;
    }

    /// **\[decision\]** When the event iteration does not settle, the chatter guard chooses the
    /// mode as in Co-Simulation and the instance returns `fmi2Warning`; the importer goes on
    /// in that mode (Co-Simulation turns events off for the rest of its step, Model Exchange
    /// has no such step), and an indicator already negative there signals again.
    fn event_update(&mut self, report: &mut StepReport) -> Result<bool, String> {
        report.clear();
        let before = self.x;
        integrator::decide_mode(&mut self.sys, self.t, &mut self.x, report)
            .map_err(|e| e.message)?;
        Ok(self.x != before)
    }
}

/// The encoding of a dynamic state (postcard: fields in declaration order, floats as their
/// IEEE bytes, so that a round trip is exact).
pub fn encode<T: Serialize>(state: &T) -> Result<Vec<u8>, String> {
    postcard::to_allocvec(state).map_err(|e| format!("the dynamic state could not be encoded: {e}"))
}

/// A dynamic state from its encoding, every byte used.
pub fn decode<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, String> {
    let (state, rest) = postcard::take_from_bytes(bytes)
        .map_err(|e| format!("the dynamic state does not decode: {e}"))?;
    if !rest.is_empty() {
        return Err(format!(
            "the dynamic state has {} bytes left over",
            rest.len()
        ));
    }
    Ok(state)
}

// Checks of the fields of a dynamic state; each message names the field, its value and the
// rule.

/// Held inputs: finite, as `fmi2DoStep` requires of the inputs it holds.
pub fn held_inputs(inputs: &[(&str, f64)]) -> Result<(), String> {
    for &(name, v) in inputs {
        finite(&format!("the held input {name}"), v)?;
    }
    Ok(())
}

/// The sign a model remembers of a relative speed: +1 or -1.
pub fn sign(field: &str, v: f64) -> Result<(), String> {
    if v == 1.0 || v == -1.0 {
        Ok(())
    } else {
        Err(format!("{field} ({v}) must be 1 or -1", v = Num(v)))
    }
}

/// A table region ([`Axis::segment`]): `0..=n` on a table with `n` breakpoints, 0 without one.
pub fn region(field: &str, seg: usize, axis: Option<&Axis>) -> Result<(), String> {
    match axis {
        Some(axis) => {
            let n = axis.breakpoints().len();
            if seg > n {
                return Err(format!(
                    "{field} ({seg}) must be at most {n}, the regions of {} being 0 to {n}",
                    axis.name()
                ));
            }
        }
        None if seg != 0 => {
            return Err(format!(
                "{field} ({seg}) must be 0: this configuration has no table there"
            ));
        }
        None => {}
    }
    Ok(())
}

/// A linkage contact state: a stop of `linkage`, or none (always none without a linkage).
pub fn stop(field: &str, stop: Touching, linkage: Option<&Linkage>) -> Result<(), String> {
    match (stop, linkage) {
        (None, _) => Ok(()),
        (Some(i), Some(l)) if i < l.stop_count() => Ok(()),
        (Some(i), Some(l)) => Err(format!(
            "{field} ({i}) must be below {}, the number of stops of the linkage in use",
            l.stop_count()
        )),
        (Some(i), None) => Err(format!(
            "{field} ({i}) must be none: no linkage with stops is in use"
        )),
    }
}

/// The system's own part of the dynamic state ([`System::Discrete`]) of the models with a mode
/// and a linkage trajectory (the Cone, the Dog's friction clutch approximation and modal
/// clutch): the inputs held over the last step, the mode, and where the trajectory started.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeldMode<U, M> {
    pub u: U,
    pub mode: M,
    pub linkage: LinkageStart,
}

impl<U, M> HeldMode<U, M> {
    pub fn new(u: U, mode: M, linkage_path: &(f64, Trajectory)) -> HeldMode<U, M> {
        HeldMode {
            u,
            mode,
            linkage: LinkageStart::of(linkage_path),
        }
    }
}

/// Where and when a linkage's exact trajectory started: saved instead of the trajectory, which
/// the model computes from it, its contact state and its force as it does when it starts one.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinkageStart {
    t0: f64,
    x_e0: f64,
}

impl LinkageStart {
    pub fn of(path: &(f64, Trajectory)) -> LinkageStart {
        LinkageStart {
            t0: path.0,
            x_e0: path.1.start(),
        }
    }

    /// The start, checked: finite, and not after the state's time `t`.
    pub fn checked(&self, t: f64) -> Result<(f64, f64), String> {
        finite("the linkage trajectory's start time", self.t0)?;
        finite("the linkage trajectory's start position", self.x_e0)?;
        if self.t0 > t {
            return Err(format!(
                "the linkage trajectory's start time ({}) must not lie after the state's time \
                 ({})",
                Num(self.t0),
                Num(t)
            ));
        }
        Ok((self.t0, self.x_e0))
    }
}
