//! Integration of a hybrid model over one communication step, with event location.
//!
//! A model is a set of discrete modes with a smooth right-hand side inside each mode
//! ([`Hybrid`]). Within a step the mode is frozen; sign changes of mode-specific event
//! indicators are located on the dense output, the model's event iteration picks the next mode
//! and projects the state, and integration restarts keeping the step-size hint. The step lands
//! exactly on its end time.
//!
//! # Why our own integrator and not a crate
//! Measured before the project started (`docs/design/numerics.md`): the general ODE crates did not
//! fit. `differential-equations`' DOPRI5 costs 3-4x a focused one through per-call setup and heap
//! vectors, and its implicit methods aborted on impact transients; `diffsol` allocates and pulls in
//! nalgebra and faer; `ode_solvers` has no root finding; `russell_ode` needs a system BLAS. Inside
//! `fmi2DoStep` we need an integrator that allocates nothing, locates events on its dense output,
//! restarts cheaply after an event, and whose whole state is plain data so that an FMU state is a
//! copy. [`dopri5::Dopri5`] with [`advance`] is that, in a few hundred lines.

use crate::variables::Num;

pub mod dopri5;
pub mod events;

pub use dopri5::{Dopri5, Rhs};
pub use events::Indicators;

/// Event indicators a mode may use.
pub const MAX_INDICATORS: usize = 12;
/// Events allowed in one communication step before the chatter guard acts.
pub const MAX_EVENTS_PER_STEP: usize = 64;
/// Integrator steps one communication step may take. Far more than any sensible step needs
/// (a few per doStep with the default inputs; a 10 s step through a 100-breakpoint table a few
/// thousand), and about a second of work: a step that needs more (a communication step many
/// orders of magnitude too long, or a parameter making the model stiff beyond what the
/// explicit method can follow) fails with a message instead of never returning.
pub const MAX_STEPS_PER_ADVANCE: u64 = 2_000_000;
/// Passes of the event iteration at one instant before it is declared non-convergent.
const MAX_MODE_PASSES: usize = 10;

/// A failed step, with the message for the importer's log.
#[derive(Clone, Debug, PartialEq)]
pub struct StepError {
    pub message: String,
}

impl StepError {
    pub fn new(message: impl Into<String>) -> StepError {
        StepError {
            message: message.into(),
        }
    }
}

/// A mode change, by mode names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Transition {
    pub from: &'static str,
    pub to: &'static str,
}

/// A mode change at an instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    pub t: f64,
    pub transition: Transition,
}

/// What happened during one communication step: the events (for `logEvents`) and whether the
/// chatter guard had to act.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    events: [Event; MAX_EVENTS_PER_STEP],
    len: usize,
    /// The chatter guard acted: too many events, or an event iteration that did not settle.
    pub chatter: Option<ChatterGuard>,
}

/// Why and where the chatter guard chose a mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChatterGuard {
    pub t: f64,
    pub reason: &'static str,
    pub mode: &'static str,
}

impl Default for StepReport {
    fn default() -> Self {
        StepReport {
            events: [Event {
                t: 0.0,
                transition: Transition { from: "", to: "" },
            }; MAX_EVENTS_PER_STEP],
            len: 0,
            chatter: None,
        }
    }
}

impl StepReport {
    pub fn clear(&mut self) {
        self.len = 0;
        self.chatter = None;
    }

    pub fn events(&self) -> &[Event] {
        &self.events[..self.len]
    }

    /// Records a mode change; `false` when the report is full.
    pub fn push(&mut self, event: Event) -> bool {
        if self.len == MAX_EVENTS_PER_STEP {
            return false;
        }
        self.events[self.len] = event;
        self.len += 1;
        true
    }
}

/// A hybrid model: a smooth right-hand side per mode, event indicators per mode, and the event
/// iteration that chooses the mode.
pub trait Hybrid<const N: usize>: Rhs<N> {
    /// Event indicators of the current mode, each non-negative while the mode holds; one
    /// becoming negative is an event, and the mode must be re-decided ([`events`]). After
    /// [`Hybrid::next_mode`] has settled, the indicators of the new mode must be non-negative.
    /// How many there are and what each means must depend on the mode (and the step's inputs)
    /// only, never on the continuous state: they are compared by index across a step.
    fn indicators(&self, t: f64, x: &[f64; N]) -> Indicators;

    /// One pass of the event iteration at an instant: decide the mode valid at `(t, x)` from
    /// the current one, projecting `x` where the new mode requires it (for example merging
    /// speeds on lock). `None` when the current mode holds.
    fn next_mode(&mut self, t: f64, x: &mut [f64; N]) -> Result<Option<Transition>, StepError>;

    /// Chatter guard: events are coming too fast. Choose the physically plausible mode at
    /// `(t, x)` and return its name; the rest of the step runs in it without events. An error
    /// (a table with `extrapolation_method = Error` left while deciding) fails the step.
    fn settle(&mut self, t: f64, x: &mut [f64; N]) -> Result<&'static str, StepError>;

    /// The motion of the current mode from `(t0, x0)` in closed form, where the model knows it
    /// (held inputs make the accelerations of a friction clutch constant, or exponential with
    /// viscous drag): [`advance`] follows it instead of integrating, and locates the events on
    /// it. `None` (the default) where only the right-hand side is known.
    fn exact(&self, t0: f64, x0: [f64; N]) -> Option<Exact<impl Fn(f64) -> [f64; N]>> {
        let _ = (t0, x0);
        None::<Exact<fn(f64) -> [f64; N]>>
    }
}

/// A mode's motion in closed form ([`Hybrid::exact`]).
pub struct Exact<F> {
    /// The state at a time from the start on.
    pub flow: F,
    /// How long from the start every indicator of the mode changes sign at most once along the
    /// flow, so that a violation within it shows at its end (for a friction clutch: until the
    /// slip passes zero, after which `|w|` turns).
    pub span: f64,
}

/// Runs the event iteration at `t` until the mode holds, recording each mode change in
/// `report` (a model may change several parts of its discrete state at one instant, one per
/// pass). `false` if it did not settle (or the report is full).
pub fn event_iteration<S: Hybrid<N>, const N: usize>(
    sys: &mut S,
    t: f64,
    x: &mut [f64; N],
    report: &mut StepReport,
) -> Result<bool, StepError> {
    for _ in 0..MAX_MODE_PASSES {
        match sys.next_mode(t, x)? {
            None => return Ok(true),
            Some(transition) => {
                if !report.push(Event { t, transition }) {
                    return Ok(false);
                }
            }
        }
    }
    Ok(false)
}

/// Decides the mode at an instant (a start, or a communication point where inputs may have
/// changed): the event iteration, and the chatter guard if it does not settle. `false` when the
/// guard chose the mode, so that events stay off for the rest of the step.
pub fn decide_mode<S: Hybrid<N>, const N: usize>(
    sys: &mut S,
    t: f64,
    x: &mut [f64; N],
    report: &mut StepReport,
) -> Result<bool, StepError> {
    let settled = event_iteration(sys, t, x, report)?;
    if !settled {
        guard(sys, t, x, report, "the event iteration did not settle")?;
    }
    Ok(settled)
}

/// Integrates `sys` from `(t, x)` to `t_end`: an event iteration first (inputs may have
/// changed at the communication point) unless the mode is settled (below), then pieces of
/// closed-form motion or steps, with event location. On return `t` is exactly `t_end`. No heap
/// allocation. The caller restarts `solver` and clears `settled` when it changed the
/// right-hand side between calls (new inputs or parameters: [`Simulation::restart`]); a mode
/// change here restarts it.
///
/// `settled` carries the mode's indicators from one call to the next: a step that ends with
/// events detected and every indicator strictly positive leaves them there, and the next call,
/// if nothing has changed in between (the caller clears `settled` whenever it changes the
/// system, its inputs or its state), starts from them instead of running the event iteration
/// again: no indicator is violated or on its boundary, so the mode holds. Debug builds check
/// that the event iteration would change nothing. The indicators are worked on where they
/// lie (a copy of them per piece, moved through the stack, cost about a tenth of a settled
/// step).
pub fn advance<S: Hybrid<N> + Clone, const N: usize>(
    sys: &mut S,
    solver: &mut Dopri5<N>,
    (t, x): (&mut f64, &mut [f64; N]),
    t_end: f64,
    report: &mut StepReport,
    settled: &mut Option<Indicators>,
) -> Result<(), StepError> {
    report.clear();
    let was_settled = settled.is_some();
    let g0 = settled.get_or_insert(Indicators::NONE);
    let outcome = advance_from(sys, solver, (t, x), t_end, report, (was_settled, g0));
    match outcome {
        Ok(true) => {}
        Ok(false) | Err(_) => *settled = None,
    }
    outcome.map(|_| ())
}

/// [`advance`] from the indicators `g0` at `t` when `was_settled`, else from the mode
/// decided first: `true` when the step ended settled, with its indicators in `g0`.
fn advance_from<S: Hybrid<N> + Clone, const N: usize>(
    sys: &mut S,
    solver: &mut Dopri5<N>,
    (t, x): (&mut f64, &mut [f64; N]),
    t_end: f64,
    report: &mut StepReport,
    (was_settled, g0): (bool, &mut Indicators),
) -> Result<bool, StepError> {
    let mut detect = if was_settled {
        debug_assert!(
            matches!(sys.clone().next_mode(*t, &mut x.clone()), Ok(None)),
            "a settled mode changed at t = {t} without a change of system, inputs or state"
        );
        true
    } else {
        let detect = decide_mode(sys, *t, x, report)?;
        if !report.events().is_empty() || report.chatter.is_some() {
            solver.restart();
        }
        *g0 = sys.indicators(*t, x);
        detect
    };
    let mut g1 = Indicators::NONE;
    let budget = solver.accepted + MAX_STEPS_PER_ADVANCE;
    // Pieces of closed-form motion count against the budget like integrator steps.
    let mut pieces = 0;
    while *t < t_end {
        if solver.accepted + pieces >= budget {
            return Err(StepError::new(format!(
                "integrator: {MAX_STEPS_PER_ADVANCE} steps did not reach t = {t_end} (now at \
                 t = {t}): the communication step is too long for the motion, or a parameter \
                 makes the model too stiff (a time constant far below the step); use shorter \
                 communication steps or check the parameters",
                t_end = Num(t_end),
                t = Num(*t)
            )));
        }
        if let Some(piece) = exact_piece(&*sys, *t, *x, t_end, detect.then_some((&*g0, &mut g1))) {
            pieces += 1;
            // The integrator's stored derivative belongs to another state now.
            solver.restart();
            match piece {
                Piece::Event(te, xe) => {
                    (*t, *x) = (te, xe);
                    detect = event_iteration_or_guard(sys, *t, x, report)?;
                    *g0 = sys.indicators(*t, x);
                }
                Piece::End(t1, x1) => {
                    (*t, *x) = (t1, x1);
                    if detect {
                        *g0 = g1;
                    }
                }
            }
            continue;
        }
        let step = solver.step_towards(sys, *t, x, t_end)?;
        debug_assert!(step.t > *t, "every accepted step advances time");
        if detect {
            g1 = sys.indicators(step.t, &step.x);
            debug_assert_eq!(
                g0.len, g1.len,
                "the indicators' layout must depend on the mode only (they are compared by index)"
            );
            let dense = solver.dense();
            let at = |s: f64| sys.indicators(s, &dense.at(s));
            if let Some((_, te)) = events::first_crossing(*t, g0, step.t, &g1, at) {
                *x = dense.at(te);
                *t = te;
                solver.restart();
                detect = event_iteration_or_guard(sys, *t, x, report)?;
                *g0 = sys.indicators(*t, x);
                continue;
            }
            *g0 = g1;
        }
        *t = step.t;
        *x = step.x;
    }
    Ok(detect && g0.values[..g0.len].iter().all(|&g| g > 0.0))
}

/// Where a piece of closed-form motion ends ([`exact_piece`]).
enum Piece<const N: usize> {
    /// At the first event within it: time and state.
    Event(f64, [f64; N]),
    /// At the end of the step or of the flow's span: time and state (and, when events are
    /// detected, the indicators there in the caller's buffer).
    End(f64, [f64; N]),
}

/// Follows the closed-form motion of the mode from `(t, x)`, if the model knows it
/// ([`Hybrid::exact`]), to `t_end` or the end of its span, and locates the first event on it
/// when `events` gives the indicators at `t` (and a buffer for those at the piece's end,
/// written when it ends without an event).
fn exact_piece<S: Hybrid<N>, const N: usize>(
    sys: &S,
    t: f64,
    x: [f64; N],
    t_end: f64,
    events: Option<(&Indicators, &mut Indicators)>,
) -> Option<Piece<N>> {
    // Borrowed where it was returned: moving it out would copy it (with `memcpy`: a motion,
    // the start state and the span are some 160 bytes for the Cone).
    let exact = sys.exact(t, x);
    let exact = exact.as_ref()?;
    // A piece shorter than the events' location tolerance would not advance time.
    let span = exact.span.max(events::time_tolerance(t, t_end - t));
    let t1 = if span < t_end - t { t + span } else { t_end };
    let x1 = (exact.flow)(t1);
    let Some((g0, g1)) = events else {
        return Some(Piece::End(t1, x1));
    };
    *g1 = sys.indicators(t1, &x1);
    let at = |s: f64| sys.indicators(s, &(exact.flow)(s));
    Some(match events::first_crossing(t, g0, t1, g1, at) {
        Some((_, te)) => Piece::Event(te, (exact.flow)(te)),
        None => Piece::End(t1, x1),
    })
}

/// The event iteration at a located event, and the chatter guard when it does not settle;
/// `false` when the guard acted, so that events stay off for the rest of the step.
fn event_iteration_or_guard<S: Hybrid<N>, const N: usize>(
    sys: &mut S,
    t: f64,
    x: &mut [f64; N],
    report: &mut StepReport,
) -> Result<bool, StepError> {
    if event_iteration(sys, t, x, report)? {
        return Ok(true);
    }
    guard(sys, t, x, report, "too many events in one step")?;
    Ok(false)
}

/// A hybrid system with its time, state and integrator: what a model keeps between
/// communication points. Plain data, so that a model state is a copy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Simulation<S, const N: usize> {
    pub sys: S,
    pub t: f64,
    pub x: [f64; N],
    pub solver: Dopri5<N>,
    /// The indicators at `t` when the last step left the mode settled there ([`advance`]);
    /// `None` after anything else changed the system, its inputs or its state.
    pub settled: Option<Indicators>,
}

impl<S, const N: usize> Simulation<S, N> {
    /// The right-hand side or the mode may have changed (new inputs or parameters): drops
    /// the integrator's stored derivative and the settled mode.
    pub fn restart(&mut self) {
        self.solver.restart();
        self.settled = None;
    }
}

fn guard<S: Hybrid<N>, const N: usize>(
    sys: &mut S,
    t: f64,
    x: &mut [f64; N],
    report: &mut StepReport,
    reason: &'static str,
) -> Result<(), StepError> {
    let mode = sys.settle(t, x)?;
    report.chatter = Some(ChatterGuard { t, reason, mode });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ball bouncing with restitution `e` under gravity: a Zeno system whose bounce times
    /// accumulate at `t_inf = t1 (1 + e) / (1 - e)`.
    #[derive(Clone, Copy)]
    struct Ball {
        e: f64,
        resting: bool,
    }
    impl Rhs<2> for Ball {
        fn derivatives(&self, _t: f64, x: &[f64; 2], dx: &mut [f64; 2]) {
            dx[0] = if self.resting { 0.0 } else { x[1] };
            dx[1] = if self.resting { 0.0 } else { -9.81 };
        }
    }
    impl Hybrid<2> for Ball {
        fn indicators(&self, _t: f64, x: &[f64; 2]) -> Indicators {
            if self.resting {
                Indicators::NONE
            } else {
                Indicators::from_slice(&[x[0]])
            }
        }
        fn next_mode(
            &mut self,
            _t: f64,
            x: &mut [f64; 2],
        ) -> Result<Option<Transition>, StepError> {
            if !self.resting && x[0] <= 0.0 && x[1] < 0.0 {
                // The bounce happens at the floor: project onto it.
                *x = [0.0, -self.e * x[1]];
                return Ok(Some(Transition {
                    from: "falling",
                    to: "rising",
                }));
            }
            Ok(None)
        }
        fn settle(&mut self, _t: f64, x: &mut [f64; 2]) -> Result<&'static str, StepError> {
            self.resting = true;
            *x = [0.0, 0.0];
            Ok("resting")
        }
    }

    fn solver() -> Dopri5<2> {
        Dopri5::new(1e-8, [1e-10, 1e-10], [true, true])
    }

    #[test]
    fn first_bounce_located_exactly() {
        // Dropped from 1 m: the ball reaches the floor at sqrt(2 / 9.81) s.
        let mut ball = Ball {
            e: 0.8,
            resting: false,
        };
        let (mut t, mut x, mut s, mut r) = (0.0, [1.0, 0.0], solver(), StepReport::default());
        advance(&mut ball, &mut s, (&mut t, &mut x), 0.5, &mut r, &mut None).unwrap();
        assert_eq!(t, 0.5);
        let t1 = (2.0 / 9.81_f64).sqrt();
        assert_eq!(r.events().len(), 1);
        assert!((r.events()[0].t - t1).abs() < 1e-12, "{}", r.events()[0].t);
        // After the bounce: v = 0.8 * g t1 upward, decelerating.
        let v = 0.8 * 9.81 * t1 - 9.81 * (0.5 - t1);
        assert!((x[1] - v).abs() < 1e-9, "{} vs {v}", x[1]);
    }

    #[test]
    fn zeno_accumulation_is_guarded() {
        let mut ball = Ball {
            e: 0.9,
            resting: false,
        };
        let (mut t, mut x, mut s, mut r) = (0.0, [1.0, 0.0], solver(), StepReport::default());
        // The bounces accumulate at t1 (1 + e) / (1 - e) = 19 t1 = 8.58 s; one step over it
        // must end, with the guard acting after MAX_EVENTS_PER_STEP bounces.
        advance(&mut ball, &mut s, (&mut t, &mut x), 10.0, &mut r, &mut None).unwrap();
        assert_eq!(t, 10.0);
        assert_eq!(r.events().len(), MAX_EVENTS_PER_STEP);
        let guard = r.chatter.expect("the guard acted");
        assert_eq!(guard.mode, "resting");
        let t_inf = 19.0 * (2.0 / 9.81_f64).sqrt();
        assert!(guard.t < t_inf && guard.t > 0.99 * t_inf, "{}", guard.t);
        assert_eq!(x, [0.0, 0.0]);
    }
}
