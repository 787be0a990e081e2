//! The generic instance: life-cycle state, variable values, experiment set-up and the model,
//! behind the FMI calls. [`crate::fmi`] turns C arguments into Rust values and calls the
//! [`Component`] methods here; this module enforces the calling sequence, the variable rules
//! and the messages, and the model ([`Model`]) does the physics.
//!
//! The getters and setters run for every input and output of every communication step, so
//! their rules cost a table lookup and a bit test per value reference
//! ([`VariableTable::check`], against the base types and roles the call admits in the current
//! state), and the values are read and written by offset ([`Values`],
//! [`VariableTable::write`]); a message, which names the variable, is built only when a
//! reference is refused. Nothing on their success path allocates (`tests/no_alloc.rs`).

pub mod lifecycle;
pub mod snapshot;

use std::any::Any;

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::integrator::{ChatterGuard, StepReport};
use crate::logging::{Category, Logger, Status};
use crate::model_description::Description;
use crate::variables::{Causality, Num, Role, Roles, Scalar, Value, Values, VariableTable};
pub use lifecycle::Interface;
use lifecycle::{Function, State};
use snapshot::Snapshot;

/// Result of an instance method: the status to return, after the message has been logged.
pub type Outcome = Result<Status, Status>;

/// What a model is set up for: the interface the instance was made for (`fmuType` of
/// `fmi2Instantiate`) and the experiment of `fmi2SetupExperiment`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Experiment {
    /// A configuration may have a form of its own for each interface (the Dog's backlash
    /// model: an exact event loop in Co-Simulation, an ODE in Model Exchange).
    pub interface: Interface,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// Relative tolerance of the internal integrator.
    pub tolerance: f64,
}

/// Relative tolerance when the importer gives none (docs/design/numerics.md).
pub const DEFAULT_TOLERANCE: f64 = 1e-6;
/// The range a requested tolerance is clamped to: below 1e-12 round-off dominates, above 1e-2
/// event location and energy bookkeeping become meaningless.
const TOLERANCE_RANGE: (f64, f64) = (1e-12, 1e-2);

impl Experiment {
    /// Checks an experiment that did not come through `fmi2SetupExperiment` (a deserialized
    /// FMU state's) against the rules that function enforces.
    pub fn check(&self) -> Result<(), String> {
        Experiment::check_times(self.start_time, self.stop_time)?;
        let tol = self.tolerance;
        let (lo, hi) = TOLERANCE_RANGE;
        if !(lo..=hi).contains(&tol) {
            return Err(format!(
                "tolerance ({tol}) must lie in [{lo:e}, {hi:e}], where fmi2SetupExperiment \
                 clamps it",
                tol = Num(tol)
            ));
        }
        Ok(())
    }
}

impl Experiment {
    /// The rules of `fmi2SetupExperiment`'s `startTime` and `stopTime`.
    fn check_times(start: f64, stop: Option<f64>) -> Result<(), String> {
        if !start.is_finite() {
            return Err(format!(
                "startTime = {start} must be a finite number",
                start = Num(start)
            ));
        }
        if let Some(stop) = stop
            && (!stop.is_finite() || stop < start)
        {
            return Err(format!(
                "stopTime = {stop} must be finite and not before startTime = {start}",
                stop = Num(stop),
                start = Num(start)
            ));
        }
        Ok(())
    }
}

impl Default for Experiment {
    fn default() -> Self {
        Experiment {
            interface: Interface::CoSimulation,
            start_time: 0.0,
            stop_time: None,
            tolerance: DEFAULT_TOLERANCE,
        }
    }
}

/// Relative time comparison used for communication points (docs/design/numerics.md: about
/// `1e-12 max(1, |t|)`, never an absolute tolerance).
pub fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0)
}

/// A model from its start on: what the instance calls between communication points. The
/// models implement it once for every Dormand-Prince simulation (`models::running`) and the
/// backlash model by its own event loop.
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
    /// The dynamic state (see the module documentation), encoded.
    fn save(&self) -> Result<Vec<u8>, String>;
    /// The model as the importer's solver drives it in Model Exchange; `None` where the
    /// running model has no Model Exchange face (the Dog's backlash event loop).
    fn exchange(&mut self) -> Option<&mut dyn Exchange<V>> {
        None
    }
    /// Installs a dynamic state that [`Running::save`] encoded, after checking it against this
    /// configuration; the message names the field, its value and the rule it breaks.
    fn install(&mut self, state: &[u8]) -> Result<(), String>;
}

/// A running model in Model Exchange (FMI 2.0 chapter 3): the importer's solver sets the time
/// and the continuous states and integrates the derivatives; the model decides its discrete
/// state only at events ([`Exchange::event_update`]). The continuous states, event
/// indicators and mode decisions are the ones the Co-Simulation step uses.
pub trait Exchange<V> {
    /// Takes the inputs in `v` (the importer sets them in either mode).
    fn take_inputs(&mut self, v: &V);
    fn set_time(&mut self, t: f64);
    /// The continuous states into `x`, which has as many elements as the description
    /// declares (the instance checks the importer's arrays against it).
    fn states(&self, x: &mut [f64]);
    fn set_states(&mut self, x: &[f64]);
    /// The time derivatives of the states in the current discrete state.
    fn derivatives(&self, dx: &mut [f64]);
    /// The event indicators of the current discrete state, in the domains of FMI 2.0
    /// section 3.1 (an event when one changes between `> 0` and `<= 0`), then `1.0` in the
    /// slots it does not use; `z` has the FMU's `numberOfEventIndicators` elements.
    fn indicators(&self, z: &mut [f64]);
    /// The states' nominal magnitudes (what their integration tolerances scale with).
    fn nominals(&self, out: &mut [f64]);
    /// The event iteration at the current time and state: the discrete state that holds
    /// there, the states projected where it requires (speeds merged on lock), the mode
    /// changes recorded in `report`. `true` when the continuous states changed.
    fn event_update(&mut self, report: &mut StepReport) -> Result<bool, String>;
}

/// A clutch model behind the generic instance.
pub trait Model: Sized + Clone + Send + 'static {
    /// The model's variables (inputs, parameters, outputs), declared with
    /// [`crate::model_variables!`].
    type Vars: Default + Clone + Send + Serialize + DeserializeOwned + 'static;

    /// The model description, computed once.
    fn description() -> &'static Description<Self::Vars>;

    /// Validates the parameters and sets up the model at the start time, before any decision
    /// of its discrete state. The error names the parameter, its value and the rule.
    fn configure(vars: &Self::Vars, experiment: &Experiment) -> Result<Self, String>;

    /// Takes changed tunable parameters from `vars`; an invalid change is rejected with a
    /// message and leaves the model unchanged.
    fn retune(&mut self, vars: &Self::Vars) -> Result<(), String>;

    /// The running model behind the calls below.
    fn running(&self) -> &dyn Running<Self::Vars>;
    fn running_mut(&mut self) -> &mut dyn Running<Self::Vars>;

    /// Validates the parameters and inputs and sets up the state at the start time
    /// (`fmi2ExitInitializationMode`). The error names the parameter, its value and the rule.
    /// The mode decision at the start time is recorded in `report` (for `logEvents`).
    fn initialize(
        vars: &Self::Vars,
        experiment: &Experiment,
        report: &mut StepReport,
    ) -> Result<Self, String> {
        let mut model = Self::configure(vars, experiment)?;
        model.running_mut().start(vars, report)?;
        Ok(model)
    }

    /// Advances to `t_end` with the inputs in `vars` held constant.
    fn do_step(
        &mut self,
        vars: &Self::Vars,
        t_end: f64,
        report: &mut StepReport,
    ) -> Result<(), String> {
        self.running_mut().do_step(vars, t_end, report)
    }

    /// Current time of the model.
    fn time(&self) -> f64 {
        self.running().time()
    }

    /// Writes every output into `vars`.
    fn write_outputs(&self, vars: &mut Self::Vars) {
        self.running().write_outputs(vars);
    }

    /// Integrator statistics (accepted, rejected steps) for `logAll`.
    fn statistics(&self) -> (u64, u64) {
        self.running().statistics()
    }
}

/// The FMI calls on an instance, with C arguments already turned into Rust values.
pub trait Component {
    fn logger(&self) -> &Logger;
    /// Marks the instance unusable after a panic was caught inside it.
    fn poison(&mut self);
    /// Checks that `function` may be called now; logs and returns the error otherwise.
    fn enter(&mut self, function: Function) -> Result<(), Status>;

    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Outcome;
    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Outcome;
    fn enter_initialization_mode(&mut self) -> Outcome;
    fn exit_initialization_mode(&mut self) -> Outcome;
    fn terminate(&mut self) -> Outcome;
    fn reset(&mut self) -> Outcome;

    /// `fmi2Get*`: checks every value reference (exists, base type of `function`), then
    /// passes each value to `out` with its index. The FMUs have no String variables, so a
    /// String value reference never passes the check.
    fn get(&mut self, function: Function, vr: &[u32], out: &mut dyn FnMut(usize, Value))
    -> Outcome;
    /// `fmi2Get*` as the C boundary calls it: the checks of [`Component::get`] (and, in
    /// initialization mode, the outputs computed if `vr` names one), then the variables to
    /// read each value from, by value reference and type ([`Values::read`]): a few loads per
    /// value, no call per value.
    ///
    /// This and the typed setters and [`Component::do_step`] check first that the call is
    /// allowed now ([`Component::enter`]): the C boundary calls them without its own check.
    fn readable(&mut self, function: Function, vr: &[u32]) -> Result<Values<'_>, Status>;
    /// `fmi2Set*`: checks every value reference (exists, base type, settable now), then sets
    /// the values; a tunable parameter change is validated first and rejected as a whole.
    fn set(&mut self, function: Function, vr: &[u32], value: &dyn Fn(usize) -> Value) -> Outcome;
    /// `fmi2SetReal`, as [`Component::set`] with the values in an array.
    fn set_reals(&mut self, vr: &[u32], value: &[f64]) -> Outcome;
    /// `fmi2SetInteger`, as [`Component::set`] with the values in an array.
    fn set_integers(&mut self, vr: &[u32], value: &[i32]) -> Outcome;
    /// `fmi2SetBoolean`, as [`Component::set`] with the values as C passes them (`fmi2Boolean`,
    /// an `int`): any nonzero value is true.
    fn set_booleans(&mut self, vr: &[u32], value: &[i32]) -> Outcome;

    fn do_step(&mut self, t: f64, h: f64) -> Outcome;
    fn last_successful_time(&self) -> f64;

    // Model Exchange (FMI 2.0 chapter 3).
    fn set_time(&mut self, t: f64) -> Outcome;
    fn set_continuous_states(&mut self, x: &[f64]) -> Outcome;
    /// `fmi2GetContinuousStates`, `fmi2GetDerivatives`, `fmi2GetEventIndicators` or
    /// `fmi2GetNominalsOfContinuousStates` (`function` says which) into the importer's array.
    fn get_continuous(&mut self, function: Function, out: &mut [f64]) -> Outcome;
    fn enter_event_mode(&mut self) -> Outcome;
    /// `fmi2NewDiscreteStates`: the status and `valuesOfContinuousStatesChanged` (the event
    /// iteration runs to its end in one call, so no further call is needed).
    fn new_discrete_states(&mut self) -> Result<(Status, bool), Status>;
    fn enter_continuous_time_mode(&mut self) -> Outcome;

    /// Rejects the call: logs `function: message` and returns `fmi2Error` (bad arguments, or a
    /// capability this FMU does not declare).
    fn reject(&mut self, function: Function, message: &str) -> Status;

    /// `fmi2GetFMUstate`: a copy of the instance's state, written into `reuse` when the
    /// importer passes one back to be overwritten (`None` is returned then), else a new one.
    fn get_state(&mut self, reuse: Option<&mut StateBox>) -> Result<Option<StateBox>, Status>;
    /// `fmi2SetFMUstate`: restores a state taken from an instance of the same model.
    fn set_state(&mut self, state: &StateBox) -> Outcome;
    /// The serialized form of `state` (`fmi2SerializedFMUstateSize`, `fmi2SerializeFMUstate`).
    fn serialize_state(&mut self, function: Function, state: &StateBox) -> Result<Vec<u8>, Status>;
    /// `fmi2DeSerializeFMUstate`: the state in `bytes`, checked as a whole.
    fn deserialize_state(&mut self, bytes: &[u8]) -> Result<StateBox, Status>;
}

/// An FMU state as the C boundary holds it: a [`Snapshot`] of the instance's model, typed at
/// run time (a state handed to an instance of the other model is told apart and rejected).
pub type StateBox = Box<dyn Any + Send>;

/// One instance of model `M`. Everything but the logger is plain data.
pub struct Instance<M: Model> {
    log: Logger,
    /// The model's variable table (`M::description().table`), held to skip the lazy static's
    /// check on every access.
    table: &'static VariableTable<M::Vars>,
    state: State,
    vars: M::Vars,
    experiment: Experiment,
    model: Option<M>,
    report: StepReport,
    last_successful_time: f64,
}

impl<M: Model> Instance<M> {
    /// A Co-Simulation instance.
    pub fn new(log: Logger) -> Instance<M> {
        Instance::for_interface(log, Interface::CoSimulation)
    }

    pub fn for_interface(log: Logger, interface: Interface) -> Instance<M> {
        Instance {
            log,
            table: &M::description().table,
            state: State::Instantiated,
            vars: M::Vars::default(),
            experiment: Experiment {
                interface,
                ..Experiment::default()
            },
            model: None,
            report: StepReport::default(),
            last_successful_time: 0.0,
        }
    }

    /// The interface this instance was made for.
    #[inline(always)]
    fn interface(&self) -> Interface {
        self.experiment.interface
    }

    fn fail(&mut self, function: Function, message: &str) -> Status {
        self.log.error(&format!("{}: {message}", function.name()));
        Status::Error
    }

    /// Fails the call and moves the instance to the Error state (the simulation cannot go on
    /// without fmi2Reset; the variable values stay readable).
    fn fail_into_error(&mut self, function: Function, message: &str) -> Status {
        self.state = State::Error;
        self.fail(function, message)
    }

    /// Logs `function: message` under `logAll`, formatting it only when that category is on
    /// (the test inlined into every step, the message out of its way).
    #[inline(always)]
    fn info(&self, function: Function, message: impl FnOnce() -> String) {
        if self.log.enabled(Category::All) {
            self.log_info(function, &message());
        }
    }

    #[cold]
    #[inline(never)]
    fn log_info(&self, function: Function, message: &str) {
        let text = format!("{}: {message}", function.name());
        self.log.log(Status::Ok, Category::All, &text);
    }

    fn table(&self) -> &'static VariableTable<M::Vars> {
        self.table
    }

    /// Refuses value reference `vr` of `function`, as [`VariableTable::check`] found: logs the
    /// message naming the variable and the rule, and returns `fmi2Error`.
    #[cold]
    #[inline(never)]
    fn refuse(&mut self, function: Function, vr: u32, setting: bool) -> Status {
        let message = self.refusal(function, vr, setting);
        self.fail(function, &message)
    }

    fn refusal(&self, function: Function, vr: u32, setting: bool) -> String {
        let base = function.base_type().expect("a getter or setter");
        let table = self.table();
        let Some(access) = table.access(vr) else {
            return format!(
                "value reference {vr} does not exist (this FMU has value references 0 to {})",
                table.len() - 1
            );
        };
        let name = table.name(vr).unwrap_or_default();
        let actual = access.base;
        if actual != base {
            let verb = if setting { "Set" } else { "Get" };
            return format!(
                "value reference {vr} is {name}, a variable of type {}; use fmi2{verb}{} for it",
                actual.name(),
                actual.name()
            );
        }
        if access.role == Role::Output {
            let what = match table.field(vr).map(|f| f.meta.causality) {
                Some(Causality::Local) => {
                    "a local variable the model computes (a state derivative or a state of \
                     Model Exchange)"
                }
                _ => "an output",
            };
            return format!("{name} (value reference {vr}) is {what} and cannot be set");
        }
        if access.role == Role::TunableParameter {
            return format!(
                "{name} (value reference {vr}) is a tunable parameter: it can be set between \
                 communication steps or in Event Mode, not in state {}",
                self.state
            );
        }
        format!(
            "{name} (value reference {vr}) is a fixed parameter: it can be set only before \
             fmi2ExitInitializationMode, not in state {}",
            self.state
        )
    }

    /// Refuses a call that is not allowed in the current state (out of line: the allowed
    /// call, on every call of the master loop, pays nothing for the message).
    #[cold]
    #[inline(never)]
    fn refuse_call(&mut self, function: Function) -> Status {
        if self.state == State::Fatal {
            self.log.log(
                Status::Fatal,
                Category::StatusError,
                &format!(
                    "{}: the instance is unusable after a fatal error; only fmi2FreeInstance \
                     may be called",
                    function.name()
                ),
            );
            return Status::Fatal;
        }
        if function.interface().is_some_and(|i| i != self.interface()) {
            let (mine, other) = match self.interface() {
                Interface::CoSimulation => ("a Co-Simulation", "fmi2ModelExchange"),
                Interface::ModelExchange => ("a Model Exchange", "fmi2CoSimulation"),
            };
            return self.fail(
                function,
                &format!(
                    "illegal call in state {} of {mine} instance; it needs an instance made \
                     for fmuType = {other}",
                    self.state
                ),
            );
        }
        // The states of this instance's interface only.
        let allowed = function.allowed_in().list(self.interface());
        let rule = if allowed.is_empty() {
            "it is allowed in no state: fmi2DoStep is synchronous, so no step is ever in \
             progress"
                .to_owned()
        } else {
            format!("it is allowed in {}", allowed.join(", "))
        };
        self.fail(
            function,
            &format!("illegal call in state {}; {rule}", self.state),
        )
    }

    /// The checks of a getter (every value reference exists and has the getter's base type);
    /// the outputs computed first in initialization mode.
    #[inline(always)]
    fn check_get(&mut self, function: Function, vr: &[u32]) -> Outcome {
        let base = function.base_type().expect("a getter");
        let met = self
            .table
            .check(base, vr, ANY_ROLE)
            .map_err(|r| self.refuse(function, r, false))?;
        // Outputs not computed by a step: previewed in Initialization Mode, computed from what
        // the importer set in Model Exchange (one test on the Co-Simulation path).
        let reads_outputs = met.meets(Roles::NONE.with(Role::Output));
        if reads_outputs
            && matches!(
                self.state,
                State::InitializationMode | State::EventMode | State::ContinuousTimeMode
            )
        {
            self.outputs_for(function)?;
        }
        Ok(Status::Ok)
    }

    /// In a Model Exchange state in which the importer changes time, states and inputs
    /// between calls (so outputs are computed when they are read).
    #[inline(always)]
    fn exchanging(&self) -> bool {
        matches!(self.state, State::EventMode | State::ContinuousTimeMode)
    }

    /// The outputs at the time, states and inputs the importer has set (Model Exchange), for
    /// getter `function`; refused while an input is not finite.
    fn refresh_outputs(&mut self, function: Function) -> Outcome {
        self.exchange_now(function)?;
        if let Some(model) = &self.model {
            // (There is one: `exchange_now` refuses without.)
            model.write_outputs(&mut self.vars);
        }
        Ok(Status::Ok)
    }

    /// The model's Model Exchange form for call `f`, refused with a message where it has none
    /// (no model).
    fn exchange(&mut self, f: Function) -> Result<&mut dyn Exchange<M::Vars>, Status> {
        if exchange_in(&mut self.model).is_none() {
            return Err(self.fail(f, NO_EXCHANGE));
        }
        Ok(exchange_in(&mut self.model).expect("checked just above"))
    }

    /// [`Instance::exchange`] for a call that evaluates the model: the inputs finite, then
    /// taken.
    fn exchange_now(&mut self, f: Function) -> Result<&mut dyn Exchange<M::Vars>, Status> {
        if let Err(m) = self.check_inputs() {
            return Err(self.fail(f, &m));
        }
        self.exchange(f)?;
        let exchange = exchange_in(&mut self.model).expect("checked by exchange");
        exchange.take_inputs(&self.vars);
        Ok(exchange)
    }

    /// Refuses an array of `len` elements where the FMU has `expected`.
    fn count(
        &mut self,
        f: Function,
        arg: &str,
        len: usize,
        expected: usize,
        what: &str,
    ) -> Outcome {
        if len == expected {
            return Ok(Status::Ok);
        }
        Err(self.fail(
            f,
            &format!("{arg} = {len} does not match the {expected} {what} of this FMU"),
        ))
    }

    /// The outputs for getter `function` where no step computed them (out of the getters'
    /// way): previewed, or refreshed in Model Exchange.
    #[cold]
    #[inline(never)]
    fn outputs_for(&mut self, function: Function) -> Outcome {
        match self.state {
            State::InitializationMode => self.preview_for(function),
            _ => self.refresh_outputs(function),
        }
    }

    /// The outputs computed for getter `function` in initialization mode, or its failure (it
    /// makes a model).
    fn preview_for(&mut self, function: Function) -> Outcome {
        self.preview_outputs()
            .map_err(|m| self.fail(function, &format!("outputs cannot be computed yet: {m}")))?;
        Ok(Status::Ok)
    }

    /// A setter: checks every value reference, then writes value `i` into `vr[i]` with
    /// `write`, which returns `None` only for a value reference that did not pass the checks.
    fn set_with(
        &mut self,
        function: Function,
        vr: &[u32],
        mut write: impl FnMut(&mut M::Vars, usize, u32) -> Option<()>,
    ) -> Outcome {
        let base = function.base_type().expect("a setter");
        let met = self
            .table
            .check(base, vr, settable_in(self.state))
            .map_err(|r| self.refuse(function, r, true))?;
        if matches!(self.state, State::StepComplete | State::EventMode) && met.meets(PARAMETERS) {
            return self.retune_with(function, vr, write);
        }
        for (i, &r) in vr.iter().enumerate() {
            write(&mut self.vars, i, r).expect("checked above");
        }
        Ok(Status::Ok)
    }

    /// A change of tunable parameters between steps: made on a copy of the variables, which
    /// the model validates, and taken as a whole. Out of line, as the copy would take the
    /// setters' stack frame from a few words to kilobytes.
    #[inline(never)]
    fn retune_with(
        &mut self,
        function: Function,
        vr: &[u32],
        mut write: impl FnMut(&mut M::Vars, usize, u32) -> Option<()>,
    ) -> Outcome {
        let mut next = self.vars.clone();
        for (i, &r) in vr.iter().enumerate() {
            write(&mut next, i, r).expect("checked above");
        }
        let model = self
            .model
            .as_mut()
            .expect("a model exists after initialization");
        if let Err(m) = model.retune(&next) {
            return Err(self.fail(function, &format!("rejected, nothing changed: {m}")));
        }
        self.vars = next;
        Ok(Status::Ok)
    }

    /// A typed setter: the values in an array, converted by `convert`.
    fn set_array<C: Copy, T: Scalar>(
        &mut self,
        function: Function,
        vr: &[u32],
        value: &[C],
        convert: impl Fn(C) -> T,
    ) -> Outcome {
        self.enter(function)?;
        let table = self.table();
        self.set_with(function, vr, |vars, i, r| {
            table.write(vars, r, convert(value[i]))
        })
    }

    /// Outputs as they would be after initialization with the current values (reading outputs
    /// during initialization mode). Out of line: the model it makes would take the getters'
    /// stack frame from a few words to kilobytes.
    #[inline(never)]
    fn preview_outputs(&mut self) -> Result<(), String> {
        let model = self.preview_model()?;
        model.write_outputs(&mut self.vars);
        Ok(())
    }

    /// The model that initialization would start from the current values.
    fn preview_model(&self) -> Result<M, String> {
        self.check_inputs()?;
        M::initialize(&self.vars, &self.experiment, &mut StepReport::default())
    }

    /// [`Component::get_continuous`] without a model: of the model that initialization would
    /// start from the current values (out of line, as [`Instance::preview_outputs`]).
    #[cold]
    #[inline(never)]
    fn preview_continuous(&mut self, function: Function, out: &mut [f64]) -> Outcome {
        let mut model = match self.preview_model() {
            Ok(model) => model,
            Err(m) => return Err(self.fail(function, &format!("cannot be computed yet: {m}"))),
        };
        // (Its inputs are those of the current values.)
        let Some(exchange) = model.running_mut().exchange() else {
            return Err(self.fail(function, NO_EXCHANGE));
        };
        read_continuous(exchange, function, out);
        Ok(Status::Ok)
    }

    /// `Warning`, logged, when the chatter guard had to choose the mode in the last
    /// computation; `Ok` otherwise.
    #[inline(always)]
    fn chatter_status(&self, f: Function) -> Status {
        match self.report.chatter {
            Some(guard) => self.chatter_warning(f, guard),
            None => Status::Ok,
        }
    }

    #[cold]
    #[inline(never)]
    fn chatter_warning(&self, f: Function, guard: ChatterGuard) -> Status {
        self.log.warning(&format!(
            "{}: at t = {}: {}; chose mode {} for the rest of the step",
            f.name(),
            Num(guard.t),
            guard.reason,
            guard.mode
        ));
        Status::Warning
    }

    /// Logs the mode changes of the last step (or of initialization) under `logEvents`.
    #[inline(always)]
    fn log_events(&self) {
        if self.log.enabled(Category::Events) {
            self.log_each_event();
        }
    }

    #[cold]
    #[inline(never)]
    fn log_each_event(&self) {
        for e in self.report.events() {
            let text = format!(
                "t = {}: {} -> {}",
                Num(e.t),
                e.transition.from,
                e.transition.to
            );
            self.log.log(Status::Ok, Category::Events, &text);
        }
    }

    /// The first variable of `causality` (Input or Output) with a NaN or infinite value.
    fn non_finite(&self, causality: Causality) -> Option<(&'static str, f64)> {
        self.table().non_finite(&self.vars, causality)
    }

    /// A NaN or infinite input is rejected before the step; the message names it.
    #[inline]
    fn check_inputs(&self) -> Result<(), String> {
        match self.non_finite(Causality::Input) {
            Some((name, v)) => Err(format!(
                "input {name} is {v}; inputs must be finite numbers",
                v = Num(v)
            )),
            None => Ok(()),
        }
    }

    /// A NaN or infinite output after initialization or a step: the inputs or parameters took
    /// the model beyond what floating point can represent (a torque near 1e308, an inertia
    /// near 0). The message names the first such output.
    #[inline]
    fn check_outputs(&self) -> Result<(), String> {
        match self.non_finite(Causality::Output) {
            Some((name, v)) => Err(format!(
                "output {name} became {v}: the inputs or parameters are beyond what the model \
                 can compute in floating point (for example a torque near 1e308 or an inertia \
                 near 0); use fmi2Reset or fmi2SetFMUstate to go on",
                v = Num(v)
            )),
            None => Ok(()),
        }
    }
}

impl<M: Model> Component for Instance<M> {
    fn logger(&self) -> &Logger {
        &self.log
    }

    fn poison(&mut self) {
        self.state = State::Fatal;
    }

    #[inline]
    fn enter(&mut self, function: Function) -> Result<(), Status> {
        if function.allowed(self.state, self.interface()) {
            return Ok(());
        }
        Err(self.refuse_call(function))
    }

    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Outcome {
        self.log
            .set_debug_logging(on, categories)
            .map_err(|m| self.fail(Function::SetDebugLogging, &m))?;
        Ok(Status::Ok)
    }

    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Outcome {
        let f = Function::SetupExperiment;
        Experiment::check_times(start, stop).map_err(|m| self.fail(f, &m))?;
        let mut status = Status::Ok;
        let tolerance = match tolerance {
            None => DEFAULT_TOLERANCE,
            Some(tol) if !(tol.is_finite() && tol > 0.0) => {
                return Err(self.fail(
                    f,
                    &format!(
                        "tolerance = {tol} must be a positive number",
                        tol = Num(tol)
                    ),
                ));
            }
            Some(tol) => {
                let (lo, hi) = TOLERANCE_RANGE;
                let used = tol.clamp(lo, hi);
                if used != tol {
                    self.log.warning(&format!(
                        "{}: tolerance = {tol:e} is outside [{lo:e}, {hi:e}]; using {used:e}",
                        f.name()
                    ));
                    status = Status::Warning;
                }
                used
            }
        };
        self.experiment = Experiment {
            interface: self.interface(),
            start_time: start,
            stop_time: stop,
            tolerance,
        };
        self.info(f, || format!("{:?}", self.experiment));
        Ok(status)
    }

    fn enter_initialization_mode(&mut self) -> Outcome {
        self.state = State::InitializationMode;
        Ok(Status::Ok)
    }

    fn exit_initialization_mode(&mut self) -> Outcome {
        let f = Function::ExitInitializationMode;
        self.check_inputs()
            .map_err(|m| self.fail_into_error(f, &m))?;
        let mut model = M::initialize(&self.vars, &self.experiment, &mut self.report)
            .map_err(|m| self.fail_into_error(f, &m))?;
        if self.interface() == Interface::ModelExchange && model.running_mut().exchange().is_none()
        {
            return Err(self.fail_into_error(f, NO_EXCHANGE));
        }
        model.write_outputs(&mut self.vars);
        self.log_events();
        self.check_outputs()
            .map_err(|m| self.fail_into_error(f, &format!("at the start time: {m}")))?;
        self.last_successful_time = model.time();
        self.model = Some(model);
        self.state = self.interface().initialized();
        self.info(f, || {
            format!("initialized at t = {}", Num(self.last_successful_time))
        });
        Ok(self.chatter_status(f))
    }

    /// In Model Exchange the outputs stay readable as they are at the time, states and inputs
    /// last set (they are computed here, where the modes that compute them on reading end).
    fn terminate(&mut self) -> Outcome {
        if self.exchanging() && self.check_inputs().is_ok() {
            if let Some(exchange) = exchange_in(&mut self.model) {
                exchange.take_inputs(&self.vars);
            }
            if let Some(model) = &self.model {
                model.write_outputs(&mut self.vars);
            }
        }
        self.state = State::Terminated;
        Ok(Status::Ok)
    }

    /// Back to the state right after `fmi2Instantiate`: start values, default experiment, no
    /// model. Name, callbacks and the debug logging settings are kept (they belong to the
    /// importer, not to the simulation).
    fn reset(&mut self) -> Outcome {
        self.state = State::Instantiated;
        self.vars = M::Vars::default();
        self.experiment = Experiment {
            interface: self.interface(),
            ..Experiment::default()
        };
        self.model = None;
        self.report = StepReport::default();
        self.last_successful_time = 0.0;
        Ok(Status::Ok)
    }

    fn get(
        &mut self,
        function: Function,
        vr: &[u32],
        out: &mut dyn FnMut(usize, Value),
    ) -> Outcome {
        self.check_get(function, vr)?;
        let table = self.table();
        for (i, &r) in vr.iter().enumerate() {
            out(i, table.get(&self.vars, r).expect("checked above"));
        }
        Ok(Status::Ok)
    }

    fn readable(&mut self, function: Function, vr: &[u32]) -> Result<Values<'_>, Status> {
        self.enter(function)?;
        self.check_get(function, vr)?;
        Ok(self.table().values(&self.vars))
    }

    fn set(&mut self, function: Function, vr: &[u32], value: &dyn Fn(usize) -> Value) -> Outcome {
        let table = self.table();
        self.set_with(function, vr, |vars, i, r| table.set(vars, r, value(i)))
    }

    fn set_reals(&mut self, vr: &[u32], value: &[f64]) -> Outcome {
        self.set_array(Function::SetReal, vr, value, |x: f64| x)
    }

    fn set_integers(&mut self, vr: &[u32], value: &[i32]) -> Outcome {
        self.set_array(Function::SetInteger, vr, value, |x: i32| x)
    }

    fn set_booleans(&mut self, vr: &[u32], value: &[i32]) -> Outcome {
        self.set_array(Function::SetBoolean, vr, value, |b: i32| b != 0)
    }

    fn do_step(&mut self, t: f64, h: f64) -> Outcome {
        let f = Function::DoStep;
        self.enter(f)?;
        let now = self.last_successful_time;
        if !t.is_finite() || !same_time(t, now) {
            return Err(self.fail(
                f,
                &format!(
                    "currentCommunicationPoint = {t} is not the FMU's time {now}; steps must \
                     continue from the last communication point",
                    t = Num(t),
                    now = Num(now)
                ),
            ));
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(self.fail(
                f,
                &format!("communicationStepSize = {h} must be positive", h = Num(h)),
            ));
        }
        let t_end = t + h;
        if let Some(stop) = self.experiment.stop_time
            && t_end > stop
            && !same_time(t_end, stop)
        {
            return Err(self.fail(
                f,
                &format!(
                    "the step to t = {t_end} goes past stopTime = {stop} set in \
                     fmi2SetupExperiment",
                    t_end = Num(t_end),
                    stop = Num(stop)
                ),
            ));
        }
        // Rejected before anything changes: the instance stays usable at its last good state.
        if let Err(m) = self.check_inputs() {
            return Err(self.fail(f, &format!("rejected, nothing changed: {m}")));
        }
        let model = self.model.as_mut().expect("a model exists in StepComplete");
        if let Err(m) = model.do_step(&self.vars, t_end, &mut self.report) {
            return Err(self.fail_into_error(f, &m));
        }
        model.write_outputs(&mut self.vars);
        let (accepted, rejected) = model.statistics();
        self.log_events();
        // The state reached is not a result: the step fails, and the instance stays at t.
        if let Err(m) = self.check_outputs() {
            return Err(self.fail_into_error(
                f,
                &format!("the step to t = {t_end}: {m}", t_end = Num(t_end)),
            ));
        }
        self.last_successful_time = t_end;
        self.info(f, || {
            format!(
                "t = {t_end}: {accepted} accepted, {rejected} rejected integrator steps so far",
                t_end = Num(t_end)
            )
        });
        Ok(self.chatter_status(f))
    }

    fn last_successful_time(&self) -> f64 {
        self.last_successful_time
    }

    fn set_time(&mut self, t: f64) -> Outcome {
        if !t.is_finite() {
            let m = format!("time = {t} must be a finite number", t = Num(t));
            return Err(self.fail(Function::SetTime, &m));
        }
        self.exchange(Function::SetTime)?.set_time(t);
        // The time of an FMU state: `snapshot` checks that its model is there.
        self.last_successful_time = t;
        Ok(Status::Ok)
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Outcome {
        let f = Function::SetContinuousStates;
        let n = M::description().info.exchange.states.len();
        self.count(f, "nx", x.len(), n, "continuous states")?;
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            let m = format!(
                "x[{i}] = {v}; continuous states must be finite numbers",
                v = Num(x[i])
            );
            return Err(self.fail(f, &m));
        }
        self.exchange(f)?.set_states(x);
        Ok(Status::Ok)
    }

    fn get_continuous(&mut self, function: Function, out: &mut [f64]) -> Outcome {
        let e = &M::description().info.exchange;
        let (nx, nz) = (e.states.len(), e.event_indicators);
        match function {
            Function::GetEventIndicators => {
                self.count(function, "ni", out.len(), nz, "event indicators")?
            }
            _ => self.count(function, "nx", out.len(), nx, "continuous states")?,
        };
        if self.model.is_none() {
            // Before initialization (or after it failed): of the model the current values
            // would start.
            return self.preview_continuous(function, out);
        }
        // States and nominals are what was set and what the parameters give; derivatives and
        // indicators are evaluated with the inputs, which must be finite then.
        let exchange = match function {
            Function::GetDerivatives | Function::GetEventIndicators => {
                self.exchange_now(function)?
            }
            _ => self.exchange(function)?,
        };
        read_continuous(exchange, function, out);
        Ok(Status::Ok)
    }

    fn enter_event_mode(&mut self) -> Outcome {
        self.state = State::EventMode;
        Ok(Status::Ok)
    }

    fn new_discrete_states(&mut self) -> Result<(Status, bool), Status> {
        let f = Function::NewDiscreteStates;
        self.exchange_now(f)?;
        let exchange = exchange_in(&mut self.model).expect("checked by exchange_now");
        let changed = match exchange.event_update(&mut self.report) {
            Ok(changed) => changed,
            Err(m) => return Err(self.fail_into_error(f, &m)),
        };
        self.log_events();
        Ok((self.chatter_status(f), changed))
    }

    fn enter_continuous_time_mode(&mut self) -> Outcome {
        self.state = State::ContinuousTimeMode;
        Ok(Status::Ok)
    }

    fn reject(&mut self, function: Function, message: &str) -> Status {
        self.fail(function, message)
    }

    fn get_state(&mut self, reuse: Option<&mut StateBox>) -> Result<Option<StateBox>, Status> {
        let snapshot = Snapshot::<M> {
            state: self.state,
            vars: self.vars.clone(),
            experiment: self.experiment,
            model: self.model.clone(),
            last_successful_time: self.last_successful_time,
        };
        match reuse {
            None => Ok(Some(Box::new(snapshot))),
            Some(old) => match old.downcast_mut::<Snapshot<M>>() {
                Some(old) => {
                    *old = snapshot;
                    Ok(None)
                }
                None => Err(self.fail(Function::GetFmuState, OTHER_MODEL)),
            },
        }
    }

    fn set_state(&mut self, state: &StateBox) -> Outcome {
        let f = Function::SetFmuState;
        let Some(s) = state.downcast_ref::<Snapshot<M>>() else {
            return Err(self.fail(f, OTHER_MODEL));
        };
        // (Its model is the form of that interface: the Dog's backlash model has one each.)
        if s.experiment.interface != self.interface() {
            return Err(self.fail(
                f,
                &format!(
                    "FMUstate was taken from an instance for {:?} (in state {}), this instance \
                     is for {:?}; a state of a Co-Simulation instance cannot be restored into a \
                     Model Exchange instance or the other way round",
                    s.experiment.interface,
                    s.state,
                    self.interface()
                ),
            ));
        }
        self.state = s.state;
        self.vars = s.vars.clone();
        self.experiment = s.experiment;
        self.model = s.model.clone();
        self.last_successful_time = s.last_successful_time;
        self.report = StepReport::default();
        Ok(Status::Ok)
    }

    fn serialize_state(&mut self, function: Function, state: &StateBox) -> Result<Vec<u8>, Status> {
        let Some(s) = state.downcast_ref::<Snapshot<M>>() else {
            return Err(self.fail(function, OTHER_MODEL));
        };
        snapshot::serialize(s, &M::description().guid).map_err(|m| self.fail(function, &m))
    }

    fn deserialize_state(&mut self, bytes: &[u8]) -> Result<StateBox, Status> {
        let f = Function::DeSerializeFmuState;
        let s = snapshot::deserialize::<M>(bytes, &M::description().guid)
            .map_err(|m| self.fail(f, &format!("the serialized state is rejected: {m}")))?;
        Ok(Box::new(s))
    }
}

/// `fmi2GetContinuousStates`, `fmi2GetNominalsOfContinuousStates`, `fmi2GetDerivatives` or
/// `fmi2GetEventIndicators` (`function`) of `exchange` into `out`.
fn read_continuous<V>(exchange: &dyn Exchange<V>, function: Function, out: &mut [f64]) {
    match function {
        Function::GetContinuousStates => exchange.states(out),
        Function::GetNominalsOfContinuousStates => exchange.nominals(out),
        Function::GetDerivatives => exchange.derivatives(out),
        Function::GetEventIndicators => exchange.indicators(out),
        _ => unreachable!("{} reads no continuous-time quantity", function.name()),
    }
}

/// The Model Exchange form of `model`, if there is a model and it has one.
fn exchange_in<M: Model>(model: &mut Option<M>) -> Option<&mut dyn Exchange<M::Vars>> {
    model.as_mut()?.running_mut().exchange()
}

const ANY_ROLE: Roles = Roles::NONE
    .with(Role::Output)
    .with(Role::Input)
    .with(Role::FixedParameter)
    .with(Role::TunableParameter);
const PARAMETERS: Roles = Roles::NONE
    .with(Role::FixedParameter)
    .with(Role::TunableParameter);

/// The roles `fmi2Set*` may set in `state` (FMI 2.0 sections 4.2.4 and 3.2.3): anything but
/// outputs before `fmi2ExitInitializationMode`, inputs and tunable parameters between steps
/// and in Event Mode, inputs in Continuous-Time Mode. The setters are allowed in no other
/// state.
fn settable_in(state: State) -> Roles {
    match state {
        State::Instantiated | State::InitializationMode => Roles::NONE
            .with(Role::Input)
            .with(Role::FixedParameter)
            .with(Role::TunableParameter),
        State::StepComplete | State::EventMode => {
            Roles::NONE.with(Role::Input).with(Role::TunableParameter)
        }
        State::ContinuousTimeMode => Roles::NONE.with(Role::Input),
        _ => Roles::NONE,
    }
}

/// A running model without a Model Exchange form in a Model Exchange instance (every
/// configuration of both FMUs has one; the instance refuses, for a model that would not).
const NO_EXCHANGE: &str = "this configuration has no Model Exchange form; use Co-Simulation \
                           (fmuType = fmi2CoSimulation)";

const OTHER_MODEL: &str = "FMUstate is a state of another model (of the other FMU of this \
                           library); a state can only be restored into an instance of the \
                           model it was taken from";
