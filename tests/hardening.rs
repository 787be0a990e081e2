//! Hardening tests against the real shared library, for every registered model
//! (`clutch_fmu::models::MODELS`; the variables each test needs are found in the model's own):
//!
//! - every exported function that takes an instance, called in every life-cycle state that
//!   can be reached through the C API, checked against the FMI 2.0 co-simulation table of
//!   allowed calls written out here independently of `src/instance/lifecycle.rs`;
//! - NULL, huge-length, unknown and wrong-type arguments for every pointer or length argument;
//! - instance names, category names, GUIDs and resource locations with `%`, non-ASCII and
//!   invalid UTF-8 bytes, 100 kB long, with and without a logger callback;
//! - extreme values (NaN, infinities, huge, tiny, zero, negative) for every parameter and
//!   input, through initialization and 20 steps;
//! - ten instances of each model interleaved in one thread and one per thread, bit-identical
//!   to each run done alone.
//!
//! Nothing here may return `fmi2Fatal` or crash; every `fmi2Error` comes with a logged error
//! message that starts with the function's name. `tests/api.rs` covers the single cases
//! (call sequences, argument checks, FMU state, logging) in more detail; this file sweeps.

#[allow(dead_code)] // the helpers are shared with tests/api.rs; not all are used here
mod common;

use std::cell::Cell;
use std::collections::HashMap;
use std::ffi::{CStr, CString, c_void};
use std::ptr;

use clutch_fmu::models::{MODELS, Registered};
use clutch_fmu::variables::{
    BaseType, Causality, ScalarVariable, Value, Variability, value_references_of,
};
use common::*;
use fmi_sys::fmi2::*;

const FATAL: fmi2Status = fmi2Status_fmi2Fatal;
const H: f64 = 1e-3;

// ---------------------------------------------------------------------------------------------
// The models

/// What the tests need to know of a registered model: its variables, and the few that the
/// calls take as examples, found by causality and type.
struct ModelInfo {
    /// The modelIdentifier in lower case, in instance names.
    label: String,
    guid: CString,
    vrs: HashMap<String, u32>,
    /// Number of value references (valid ones are `0..count`).
    count: u32,
    scalars: Vec<ScalarVariable<'static>>,
    /// The first Real input whose start value is 0 (settable in every settable state).
    input: u32,
    /// The first Real output.
    output: u32,
    /// The first Integer output.
    int_output: u32,
    /// The first Boolean output.
    bool_output: u32,
    /// The first fixed parameter of base type Integer (an enumeration, say).
    int_parameter: u32,
    /// The first fixed Boolean parameter.
    bool_parameter: u32,
    /// Its Model Exchange form's continuous states and event indicators.
    exchange: (usize, usize),
}

impl ModelInfo {
    fn of(model: &dyn Registered) -> ModelInfo {
        let id = model.identifier();
        let scalars = model.variables();
        let first = |what: &str, f: &dyn Fn(&ScalarVariable) -> bool| {
            scalars
                .iter()
                .find(|s| f(s))
                .unwrap_or_else(|| panic!("{id} has no {what}"))
                .value_reference
        };
        let is = |s: &ScalarVariable, causality: Causality, base: BaseType| {
            s.meta.causality == causality && s.meta.kind.base_type() == base
        };
        let fixed = |s: &ScalarVariable, base: BaseType| {
            is(s, Causality::Parameter, base) && s.meta.variability == Variability::Fixed
        };
        ModelInfo {
            label: id.to_lowercase(),
            guid: CString::new(model.guid()).expect("GUID without NUL"),
            vrs: scalars
                .iter()
                .map(|s| (s.name.clone(), s.value_reference))
                .collect(),
            count: u32::try_from(scalars.len()).expect("fewer than 2^32 variables"),
            input: first("Real input starting at 0", &|s| {
                is(s, Causality::Input, BaseType::Real) && s.start == Value::Real(0.0)
            }),
            output: first("Real output", &|s| is(s, Causality::Output, BaseType::Real)),
            int_output: first("Integer output", &|s| {
                is(s, Causality::Output, BaseType::Integer)
            }),
            bool_output: first("Boolean output", &|s| {
                is(s, Causality::Output, BaseType::Boolean)
            }),
            int_parameter: first("fixed Integer parameter", &|s| fixed(s, BaseType::Integer)),
            bool_parameter: first("fixed Boolean parameter", &|s| fixed(s, BaseType::Boolean)),
            exchange: (
                model.exchange().states.len(),
                model.exchange().event_indicators,
            ),
            scalars,
        }
    }

    /// The registered model `identifier`, for the tests of one model's values.
    fn named(identifier: &str) -> ModelInfo {
        let model = clutch_fmu::models::find(identifier)
            .unwrap_or_else(|| panic!("no registered model {identifier}"));
        ModelInfo::of(model)
    }

    fn vr(&self, name: &str) -> u32 {
        *self
            .vrs
            .get(name)
            .unwrap_or_else(|| panic!("{} has no variable {name}", self.label))
    }

    /// Value references of every output of base type `base`.
    fn outputs(&self, base: BaseType) -> Vec<u32> {
        value_references_of(&self.scalars, Causality::Output, base)
    }

    /// The Real parameters, in value-reference order.
    fn real_parameters(&self) -> impl Iterator<Item = &ScalarVariable<'static>> {
        self.scalars.iter().filter(|s| {
            s.meta.causality == Causality::Parameter && s.meta.kind.base_type() == BaseType::Real
        })
    }
}

/// Every registered model, in the registry's order.
fn models() -> Vec<ModelInfo> {
    MODELS.iter().map(|&m| ModelInfo::of(m)).collect()
}

// ---------------------------------------------------------------------------------------------
// One instance

/// An instance of either model, freed on drop unless `fmi2FreeInstance` was called on it.
struct Inst {
    c: Cell<fmi2Component>,
    /// The name messages arrive under (lossy for invalid UTF-8 names, which never instantiate).
    name: String,
    _cname: CString,
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl Inst {
    /// A co-simulation instance with a logger, debug logging off.
    fn new(m: &ModelInfo, name: &str) -> Inst {
        let cname = CString::new(name).expect("instance name without NUL");
        Inst::try_raw(cname, &m.guid, true, false)
            .unwrap_or_else(|| panic!("fmi2Instantiate({name}) failed: {:?}", messages(name)))
    }

    /// `fmi2Instantiate` with the given name bytes; `None` if it returned NULL.
    fn try_raw(cname: CString, guid: &CStr, with_logger: bool, logging_on: bool) -> Option<Inst> {
        Inst::try_at(cname, guid, None, with_logger, logging_on)
    }

    /// A Model Exchange instance with a logger, debug logging off.
    fn new_me(m: &ModelInfo, name: &str) -> Inst {
        let cname = CString::new(name).expect("instance name without NUL");
        let me = fmi2Type_fmi2ModelExchange;
        Inst::try_typed(me, cname, &m.guid, None, true, false)
            .unwrap_or_else(|| panic!("fmi2Instantiate({name}) failed: {:?}", messages(name)))
    }

    /// `fmi2Instantiate` with a resource location (`None`: NULL).
    fn try_at(
        cname: CString,
        guid: &CStr,
        location: Option<&CStr>,
        with_logger: bool,
        logging_on: bool,
    ) -> Option<Inst> {
        let cs = fmi2Type_fmi2CoSimulation;
        Inst::try_typed(cs, cname, guid, location, with_logger, logging_on)
    }

    /// `fmi2Instantiate` for `fmu_type`.
    fn try_typed(
        fmu_type: fmi2Type,
        cname: CString,
        guid: &CStr,
        location: Option<&CStr>,
        with_logger: bool,
        logging_on: bool,
    ) -> Option<Inst> {
        let cb = callbacks(with_logger);
        // SAFETY: valid strings and callbacks, kept alive in the returned value.
        let c = unsafe {
            lib().fmi2Instantiate(
                cname.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                location.map_or(ptr::null(), CStr::as_ptr),
                &*cb,
                0,
                fmi2Boolean::from(logging_on),
            )
        };
        (!c.is_null()).then(|| Inst {
            c: Cell::new(c),
            name: cname.to_string_lossy().into_owned(),
            _cname: cname,
            _callbacks: cb,
        })
    }

    fn c(&self) -> fmi2Component {
        self.c.get()
    }

    /// Frees the instance now (the handle is not used again).
    fn free(&self) {
        // SAFETY: a live instance (or NULL), freed once.
        unsafe { lib().fmi2FreeInstance(self.c()) };
        self.c.set(ptr::null_mut());
    }

    fn setup(&self) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { lib().fmi2SetupExperiment(self.c(), 0, 0.0, 0.0, 0, 0.0) }
    }

    fn enter(&self) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { lib().fmi2EnterInitializationMode(self.c()) }
    }

    fn exit(&self) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { lib().fmi2ExitInitializationMode(self.c()) }
    }

    fn init(&self) {
        assert_eq!(self.setup(), OK, "{}: {:?}", self.name, self.texts());
        assert_eq!(self.enter(), OK, "{}: {:?}", self.name, self.texts());
        assert_eq!(self.exit(), OK, "{}: {:?}", self.name, self.texts());
    }

    fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { lib().fmi2DoStep(self.c(), t, h, 1) }
    }

    fn terminate(&self) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { lib().fmi2Terminate(self.c()) }
    }

    fn set(&self, vr: u32, value: Value) -> fmi2Status {
        let c = self.c();
        // SAFETY: a live instance and one-element buffers.
        unsafe {
            match value {
                Value::Real(x) => lib().fmi2SetReal(c, &vr, 1, &x),
                Value::Integer(x) => lib().fmi2SetInteger(c, &vr, 1, &x),
                Value::Boolean(x) => lib().fmi2SetBoolean(c, &vr, 1, &fmi2Boolean::from(x)),
            }
        }
    }

    fn get_reals(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: buffers of `vrs.len()` elements.
        let s = unsafe { lib().fmi2GetReal(self.c(), vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }

    fn get_integers(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut out = vec![i32::MIN; vrs.len()];
        // SAFETY: buffers of `vrs.len()` elements.
        let s =
            unsafe { lib().fmi2GetInteger(self.c(), vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }

    fn get_booleans(&self, vrs: &[u32]) -> (fmi2Status, Vec<fmi2Boolean>) {
        let mut out = vec![-1; vrs.len()];
        // SAFETY: buffers of `vrs.len()` elements.
        let s =
            unsafe { lib().fmi2GetBoolean(self.c(), vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }

    fn messages(&self) -> Vec<Message> {
        messages(&self.name)
    }

    fn texts(&self) -> Vec<String> {
        self.messages().into_iter().map(|m| m.text).collect()
    }

    /// Runs `call`, then checks its status against `expected` and the messages it logged:
    /// for `fmi2Error` an error message `function: ...` containing `needle`, for
    /// `fmi2Discard` a message `function: ...` containing `needle`, for OK no error message.
    fn expect(
        &self,
        function: &str,
        expected: fmi2Status,
        needle: &str,
        call: impl FnOnce() -> fmi2Status,
    ) {
        let before = self.messages().len();
        let status = call();
        let new: Vec<Message> = self.messages().split_off(before);
        let shown = || {
            new.iter()
                .map(|m| format!("[{}] {}", m.level, m.text))
                .collect::<Vec<_>>()
        };
        assert_ne!(
            status,
            FATAL,
            "{}: {function} returned fmi2Fatal: {:?}",
            self.name,
            shown()
        );
        assert_eq!(
            status,
            expected,
            "{}: {function} ({needle}): {:?}",
            self.name,
            shown()
        );
        let prefix = format!("{function}: ");
        match expected {
            ERROR => assert!(
                new.iter().any(|m| m.level == log::Level::Error
                    && m.text.starts_with(&prefix)
                    && m.text.contains(needle)),
                "{}: no error message from {function} containing {needle:?}: {:?}",
                self.name,
                shown()
            ),
            DISCARD => assert!(
                new.iter()
                    .any(|m| m.text.starts_with(&prefix) && m.text.contains(needle)),
                "{}: no message from {function} containing {needle:?}: {:?}",
                self.name,
                shown()
            ),
            _ => assert!(
                !new.iter().any(|m| m.level == log::Level::Error),
                "{}: {function} succeeded but logged an error: {:?}",
                self.name,
                shown()
            ),
        }
    }
}

impl Drop for Inst {
    fn drop(&mut self) {
        self.free();
    }
}

// ---------------------------------------------------------------------------------------------
// 1. Every function in every state

/// The life-cycle states reachable through the C API (StepFailed and StepCanceled need a
/// failing or asynchronous step, StepInProgress an asynchronous one, Fatal a caught panic;
/// none of them can be reached with these FMUs); EventMode and ContinuousTimeMode are a Model
/// Exchange instance's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum St {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
    EventMode,
    ContinuousTimeMode,
}

const REACHABLE: [St; 5] = [
    St::Instantiated,
    St::InitializationMode,
    St::StepComplete,
    St::Terminated,
    St::Error,
];

/// The states of a Model Exchange instance reachable through the C API.
const REACHABLE_ME: [St; 6] = [
    St::Instantiated,
    St::InitializationMode,
    St::EventMode,
    St::ContinuousTimeMode,
    St::Terminated,
    St::Error,
];

impl St {
    /// The column of the standard's co-simulation table.
    fn column(self) -> usize {
        match self {
            St::Instantiated => 0,
            St::InitializationMode => 1,
            St::StepComplete => 2,
            St::Terminated => 6,
            St::Error => 7,
            St::EventMode | St::ContinuousTimeMode => unreachable!("a Model Exchange state"),
        }
    }

    /// The column of the standard's Model Exchange table.
    fn me_column(self) -> usize {
        match self {
            St::Instantiated => 0,
            St::InitializationMode => 1,
            St::EventMode => 2,
            St::ContinuousTimeMode => 3,
            St::Terminated => 4,
            St::Error => 5,
            St::StepComplete => unreachable!("a Co-Simulation state"),
        }
    }

    fn before_init(self) -> bool {
        matches!(self, St::Instantiated | St::InitializationMode)
    }
}

/// FMI 2.0.x, section 4.2.4 (state machine of calling sequence from master to slave), the table
/// of the functions that may be called in each state of a co-simulation slave: `x` where the
/// call is allowed, `.` where it is not. Transcribed from the standard (and cross-checked
/// against the state masks of the Modelica Association's Reference FMUs, `fmi2Functions.c`),
/// independently of the FMU's own table. fmi2GetTypesPlatform, fmi2GetVersion and
/// fmi2Instantiate take no instance and are not listed; the Model Exchange functions are not
/// part of the co-simulation table.
const STANDARD_TABLE: &str = "
function                      Inst Init Cmpl InPr Fail Canc Term Err  Fatal
fmi2SetDebugLogging           x    x    x    x    x    x    x    x    .
fmi2FreeInstance              x    x    x    .    x    x    x    x    .
fmi2SetupExperiment           x    .    .    .    .    .    .    .    .
fmi2EnterInitializationMode   x    .    .    .    .    .    .    .    .
fmi2ExitInitializationMode    .    x    .    .    .    .    .    .    .
fmi2Terminate                 .    .    x    .    x    .    .    .    .
fmi2Reset                     x    x    x    .    x    x    x    x    .
fmi2GetReal                   .    x    x    .    x    x    x    x    .
fmi2GetInteger                .    x    x    .    x    x    x    x    .
fmi2GetBoolean                .    x    x    .    x    x    x    x    .
fmi2GetString                 .    x    x    .    x    x    x    x    .
fmi2SetReal                   x    x    x    .    .    .    .    .    .
fmi2SetInteger                x    x    x    .    .    .    .    .    .
fmi2SetBoolean                x    x    x    .    .    .    .    .    .
fmi2SetString                 x    x    x    .    .    .    .    .    .
fmi2GetFMUstate               x    x    x    .    x    x    x    x    .
fmi2SetFMUstate               x    x    x    .    x    x    x    x    .
fmi2FreeFMUstate              x    x    x    .    x    x    x    x    .
fmi2SerializedFMUstateSize    x    x    x    .    x    x    x    x    .
fmi2SerializeFMUstate         x    x    x    .    x    x    x    x    .
fmi2DeSerializeFMUstate       x    x    x    .    x    x    x    x    .
fmi2GetDirectionalDerivative  .    x    x    .    x    x    x    x    .
fmi2SetRealInputDerivatives   x    x    x    .    .    .    .    .    .
fmi2GetRealOutputDerivatives  .    .    x    .    x    x    x    x    .
fmi2DoStep                    .    .    x    .    .    .    .    .    .
fmi2CancelStep                .    .    .    x    .    .    .    .    .
fmi2GetStatus                 .    .    x    x    x    .    x    .    .
fmi2GetRealStatus             .    .    x    x    x    .    x    .    .
fmi2GetIntegerStatus          .    .    x    x    x    .    x    .    .
fmi2GetBooleanStatus          .    .    x    x    x    .    x    .    .
fmi2GetStringStatus           .    .    x    x    x    .    x    .    .
";

/// Whether the standard allows `function` in `state`; `None` for functions not in the
/// co-simulation table (Model Exchange).
fn allowed_by_standard(function: &str, state: St) -> Option<bool> {
    let row = STANDARD_TABLE
        .lines()
        .skip(2) // the empty first line and the header
        .map(|line| line.split_whitespace().collect::<Vec<_>>())
        .find(|cells| cells.first() == Some(&function))?;
    assert_eq!(row.len(), 10, "{function}: a name and nine columns");
    match row[1 + state.column()] {
        "x" => Some(true),
        "." => Some(false),
        other => panic!("{function}: cell {other:?}"),
    }
}

/// FMI 2.0.x, section 3.2.3 (state machine of calling sequence), the table of the functions
/// that may be called in each state of a Model Exchange FMU, transcribed from the standard
/// independently of the FMU's own table (and cross-checked against the state masks of the
/// Modelica Association's FMUs): `x` where allowed, `.` where not. In Continuous-Time Mode
/// only continuous-time inputs may be set (`fmi2SetReal`). The Co-Simulation functions are
/// allowed in none of these states.
const STANDARD_ME_TABLE: &str = "
function                          Inst Init Evnt Cont Term Err
fmi2SetDebugLogging               x    x    x    x    x    x
fmi2FreeInstance                  x    x    x    x    x    x
fmi2SetupExperiment               x    .    .    .    .    .
fmi2EnterInitializationMode       x    .    .    .    .    .
fmi2ExitInitializationMode        .    x    .    .    .    .
fmi2Terminate                     .    .    x    x    .    .
fmi2Reset                         x    x    x    x    x    x
fmi2GetReal                       .    x    x    x    x    x
fmi2GetInteger                    .    x    x    x    x    x
fmi2GetBoolean                    .    x    x    x    x    x
fmi2GetString                     .    x    x    x    x    x
fmi2SetReal                       x    x    x    x    .    .
fmi2SetInteger                    x    x    x    .    .    .
fmi2SetBoolean                    x    x    x    .    .    .
fmi2SetString                     x    x    x    .    .    .
fmi2GetFMUstate                   x    x    x    x    x    x
fmi2SetFMUstate                   x    x    x    x    x    x
fmi2FreeFMUstate                  x    x    x    x    x    x
fmi2SerializedFMUstateSize        x    x    x    x    x    x
fmi2SerializeFMUstate             x    x    x    x    x    x
fmi2DeSerializeFMUstate           x    x    x    x    x    x
fmi2GetDirectionalDerivative      .    x    x    x    x    x
fmi2EnterEventMode                .    .    x    x    .    .
fmi2NewDiscreteStates             .    .    x    .    .    .
fmi2EnterContinuousTimeMode       .    .    x    .    .    .
fmi2CompletedIntegratorStep       .    .    .    x    .    .
fmi2SetTime                       .    .    x    x    .    .
fmi2SetContinuousStates           .    .    .    x    .    .
fmi2GetDerivatives                .    .    x    x    x    x
fmi2GetEventIndicators            .    x    x    x    x    x
fmi2GetContinuousStates           .    x    x    x    x    x
fmi2GetNominalsOfContinuousStates x    .    x    x    x    x
";

/// Whether the standard allows `function` in `state` of a Model Exchange instance.
fn allowed_by_me_standard(function: &str, state: St) -> bool {
    let row = STANDARD_ME_TABLE
        .lines()
        .skip(2)
        .map(|line| line.split_whitespace().collect::<Vec<_>>())
        .find(|cells| cells.first() == Some(&function));
    let Some(row) = row else {
        return false; // a Co-Simulation function
    };
    assert_eq!(row.len(), 7, "{function}: a name and six columns");
    match row[1 + state.me_column()] {
        "x" => true,
        "." => false,
        other => panic!("{function}: cell {other:?}"),
    }
}

/// Every exported FMI 2.0 function that takes an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Fun {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

const FUNS: [Fun; 41] = [
    Fun::SetDebugLogging,
    Fun::FreeInstance,
    Fun::SetupExperiment,
    Fun::EnterInitializationMode,
    Fun::ExitInitializationMode,
    Fun::Terminate,
    Fun::Reset,
    Fun::GetReal,
    Fun::GetInteger,
    Fun::GetBoolean,
    Fun::GetString,
    Fun::SetReal,
    Fun::SetInteger,
    Fun::SetBoolean,
    Fun::SetString,
    Fun::GetFMUstate,
    Fun::SetFMUstate,
    Fun::FreeFMUstate,
    Fun::SerializedFMUstateSize,
    Fun::SerializeFMUstate,
    Fun::DeSerializeFMUstate,
    Fun::GetDirectionalDerivative,
    Fun::EnterEventMode,
    Fun::NewDiscreteStates,
    Fun::EnterContinuousTimeMode,
    Fun::CompletedIntegratorStep,
    Fun::SetTime,
    Fun::SetContinuousStates,
    Fun::GetDerivatives,
    Fun::GetEventIndicators,
    Fun::GetContinuousStates,
    Fun::GetNominalsOfContinuousStates,
    Fun::SetRealInputDerivatives,
    Fun::GetRealOutputDerivatives,
    Fun::DoStep,
    Fun::CancelStep,
    Fun::GetStatus,
    Fun::GetRealStatus,
    Fun::GetIntegerStatus,
    Fun::GetBooleanStatus,
    Fun::GetStringStatus,
];

const STATUS_KINDS: [fmi2StatusKind; 4] = [
    fmi2StatusKind_fmi2DoStepStatus,
    fmi2StatusKind_fmi2PendingStatus,
    fmi2StatusKind_fmi2LastSuccessfulTime,
    fmi2StatusKind_fmi2Terminated,
];

impl Fun {
    fn name(self) -> String {
        format!("fmi2{self:?}")
    }

    fn is_model_exchange(self) -> bool {
        matches!(
            self,
            Fun::EnterEventMode
                | Fun::NewDiscreteStates
                | Fun::EnterContinuousTimeMode
                | Fun::CompletedIntegratorStep
                | Fun::SetTime
                | Fun::SetContinuousStates
                | Fun::GetDerivatives
                | Fun::GetEventIndicators
                | Fun::GetContinuousStates
                | Fun::GetNominalsOfContinuousStates
        )
    }

    fn is_status(self) -> bool {
        matches!(
            self,
            Fun::GetStatus
                | Fun::GetRealStatus
                | Fun::GetIntegerStatus
                | Fun::GetBooleanStatus
                | Fun::GetStringStatus
        )
    }

    /// The status kinds the function is called with: every kind for the status functions.
    fn kinds(self) -> Vec<fmi2StatusKind> {
        if self.is_status() {
            STATUS_KINDS.to_vec()
        } else {
            vec![fmi2StatusKind_fmi2DoStepStatus] // unused
        }
    }
}

/// A model's instance in StepComplete that provides the FMU state and its serialized bytes.
struct Donor {
    inst: Inst,
    state: fmi2FMUstate,
    bytes: Vec<fmi2Byte>,
}

impl Donor {
    fn new(m: &ModelInfo, name: &str) -> Donor {
        let inst = Inst::new(m, name);
        inst.init();
        assert_eq!(inst.step(0.0, H), OK);
        Donor::of(inst)
    }

    /// A donor of Model Exchange states: initialized, in Event Mode.
    fn new_me(m: &ModelInfo, name: &str) -> Donor {
        let inst = Inst::new_me(m, name);
        inst.init();
        Donor::of(inst)
    }

    fn of(inst: Inst) -> Donor {
        let mut state: fmi2FMUstate = ptr::null_mut();
        let mut size = 0;
        // SAFETY: a live instance and writable out-arguments.
        unsafe {
            assert_eq!(lib().fmi2GetFMUstate(inst.c(), &mut state), OK);
            assert_eq!(
                lib().fmi2SerializedFMUstateSize(inst.c(), state, &mut size),
                OK
            );
        }
        let mut bytes = vec![0; size];
        // SAFETY: `bytes` holds `size` bytes.
        let status =
            unsafe { lib().fmi2SerializeFMUstate(inst.c(), state, bytes.as_mut_ptr(), size) };
        assert_eq!(status, OK);
        Donor { inst, state, bytes }
    }

    /// A new FMU state of the donor.
    fn fresh(&self) -> fmi2FMUstate {
        let mut s: fmi2FMUstate = ptr::null_mut();
        // SAFETY: a live instance and a writable slot.
        assert_eq!(unsafe { lib().fmi2GetFMUstate(self.inst.c(), &mut s) }, OK);
        s
    }

    /// Frees an FMU state of this model through the donor.
    fn free(&self, mut s: fmi2FMUstate) {
        // SAFETY: a live instance and a live state.
        assert_eq!(unsafe { lib().fmi2FreeFMUstate(self.inst.c(), &mut s) }, OK);
    }
}

impl Drop for Donor {
    fn drop(&mut self) {
        // SAFETY: a live instance and the donor's live state.
        unsafe { lib().fmi2FreeFMUstate(self.inst.c(), &mut self.state) };
    }
}

/// A fresh instance brought to `state`, and the FMU's time there.
fn instance_in(m: &ModelInfo, name: &str, state: St) -> (Inst, f64) {
    if state == St::Error {
        return (in_error(m, name), 0.0);
    }
    let inst = Inst::new(m, name);
    let mut t = 0.0;
    match state {
        St::Instantiated => {}
        St::InitializationMode => {
            assert_eq!(inst.setup(), OK);
            assert_eq!(inst.enter(), OK);
        }
        St::StepComplete | St::Terminated => {
            inst.init();
            assert_eq!(inst.step(0.0, H), OK);
            t = H;
            if state == St::Terminated {
                assert_eq!(inst.terminate(), OK);
            }
        }
        St::Error => unreachable!("in_error"),
        St::EventMode | St::ContinuousTimeMode => unreachable!("me_instance_in"),
    }
    (inst, t)
}

/// A Model Exchange instance of `m` in `state`, at time 0.
fn me_instance_in(m: &ModelInfo, name: &str, state: St) -> Inst {
    if state == St::Error {
        return in_error_with(m, name, Inst::new_me);
    }
    let inst = Inst::new_me(m, name);
    if state == St::Instantiated {
        return inst;
    }
    assert_eq!(inst.setup(), OK);
    assert_eq!(inst.enter(), OK);
    if state == St::InitializationMode {
        return inst;
    }
    assert_eq!(inst.exit(), OK, "{name}: {:?}", inst.texts());
    match state {
        St::EventMode => {}
        St::ContinuousTimeMode => {
            let mut info = fmi2EventInfo::default();
            // SAFETY: a live instance, a writable structure.
            unsafe {
                assert_eq!(lib().fmi2NewDiscreteStates(inst.c(), &mut info), OK);
                assert_eq!(lib().fmi2EnterContinuousTimeMode(inst.c()), OK);
            }
        }
        St::Terminated => assert_eq!(inst.terminate(), OK),
        other => unreachable!("{other:?}"),
    }
    inst
}

/// A fresh instance in the Error state: fmi2ExitInitializationMode refused an invalid
/// parameter, the first Real parameter that it refuses as NaN (it checks the parameters the
/// configuration uses, docs/design/interface.md "Both FMUs"; the first one is an inertia).
fn in_error(m: &ModelInfo, name: &str) -> Inst {
    in_error_with(m, name, Inst::new)
}

/// [`in_error`] with the instance made by `new`.
fn in_error_with(m: &ModelInfo, name: &str, new: fn(&ModelInfo, &str) -> Inst) -> Inst {
    for p in m.real_parameters() {
        let inst = new(m, name);
        assert_eq!(inst.set(p.value_reference, Value::Real(f64::NAN)), OK);
        assert_eq!(inst.setup(), OK);
        assert_eq!(inst.enter(), OK);
        match inst.exit() {
            ERROR => return inst,
            s => assert_ne!(s, FATAL, "{name}: {} = NaN: {:?}", p.name, inst.texts()),
        }
    }
    panic!(
        "{}: fmi2ExitInitializationMode accepts NaN for every Real parameter",
        m.label
    )
}

/// Calls `f` on `c` with valid arguments for an instance of `m` in state `st` at time `t`;
/// `None` for fmi2FreeInstance (no status; the caller forgets the handle).
///
/// # Safety
/// `c` is a live instance of `m` or a pointer the FMU must recognise as none.
unsafe fn invoke(
    f: Fun,
    kind: fmi2StatusKind,
    c: fmi2Component,
    m: &ModelInfo,
    donor: &Donor,
    t: f64,
    st: St,
) -> Option<fmi2Status> {
    let lib = lib();
    let (input, output) = (m.input, m.output);
    let before_init = st.before_init();
    let (nx, nz) = m.exchange;
    let mut x = [0.0; 16];
    // SAFETY: the caller's contract; every buffer holds the length passed.
    let status = unsafe {
        match f {
            Fun::SetDebugLogging => {
                let cats = [c"logEvents".as_ptr(), c"logStatusError".as_ptr()];
                lib.fmi2SetDebugLogging(c, 1, cats.len(), cats.as_ptr())
            }
            Fun::FreeInstance => {
                lib.fmi2FreeInstance(c);
                return None;
            }
            Fun::SetupExperiment => lib.fmi2SetupExperiment(c, 1, 1e-6, 0.0, 0, 0.0),
            Fun::EnterInitializationMode => lib.fmi2EnterInitializationMode(c),
            Fun::ExitInitializationMode => lib.fmi2ExitInitializationMode(c),
            Fun::Terminate => lib.fmi2Terminate(c),
            Fun::Reset => lib.fmi2Reset(c),
            Fun::GetReal => {
                let vrs = [output, input];
                let mut out = [0.0; 2];
                lib.fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
            }
            Fun::GetInteger => {
                let vrs = [m.int_output, m.int_parameter];
                let mut out = [0; 2];
                lib.fmi2GetInteger(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
            }
            Fun::GetBoolean => {
                let vrs = [m.bool_output, m.bool_parameter];
                let mut out = [0; 2];
                lib.fmi2GetBoolean(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
            }
            Fun::GetString => {
                // No String variables: the empty list is the only valid argument.
                let vrs = [output];
                let mut out: [fmi2String; 1] = [ptr::null()];
                lib.fmi2GetString(c, vrs.as_ptr(), 0, out.as_mut_ptr())
            }
            Fun::SetReal => lib.fmi2SetReal(c, &input, 1, &0.0),
            Fun::SetInteger => {
                // A fixed parameter: settable before initialization.
                let n = usize::from(before_init);
                lib.fmi2SetInteger(c, &m.int_parameter, n, &1)
            }
            Fun::SetBoolean => {
                let n = usize::from(before_init);
                lib.fmi2SetBoolean(c, &m.bool_parameter, n, &1)
            }
            Fun::SetString => {
                let v: [fmi2String; 1] = [c"x".as_ptr()];
                lib.fmi2SetString(c, &input, 0, v.as_ptr())
            }
            Fun::GetFMUstate => {
                let mut s: fmi2FMUstate = ptr::null_mut();
                let r = lib.fmi2GetFMUstate(c, &mut s);
                assert_eq!(r == OK, !s.is_null(), "a state exactly when OK");
                if !s.is_null() {
                    donor.free(s);
                }
                r
            }
            Fun::SetFMUstate => lib.fmi2SetFMUstate(c, donor.state),
            Fun::FreeFMUstate => {
                let mut s = donor.fresh();
                let r = lib.fmi2FreeFMUstate(c, &mut s);
                if r == OK {
                    assert!(s.is_null(), "freed and cleared");
                } else {
                    donor.free(s);
                }
                r
            }
            Fun::SerializedFMUstateSize => {
                let mut size = 0;
                let r = lib.fmi2SerializedFMUstateSize(c, donor.state, &mut size);
                if r == OK {
                    assert_eq!(size, donor.bytes.len());
                }
                r
            }
            Fun::SerializeFMUstate => {
                let mut buf = vec![0; donor.bytes.len()];
                let r = lib.fmi2SerializeFMUstate(c, donor.state, buf.as_mut_ptr(), buf.len());
                if r == OK {
                    assert_eq!(buf, donor.bytes);
                }
                r
            }
            Fun::DeSerializeFMUstate => {
                let mut s: fmi2FMUstate = ptr::null_mut();
                let bytes = &donor.bytes;
                let r = lib.fmi2DeSerializeFMUstate(c, bytes.as_ptr(), bytes.len(), &mut s);
                assert_eq!(r == OK, !s.is_null(), "a state exactly when OK");
                if !s.is_null() {
                    donor.free(s);
                }
                r
            }
            Fun::GetDirectionalDerivative => {
                let mut dv = 0.0;
                lib.fmi2GetDirectionalDerivative(c, &output, 1, &input, 1, &1.0, &mut dv)
            }
            Fun::EnterEventMode => lib.fmi2EnterEventMode(c),
            Fun::NewDiscreteStates => {
                let mut info = fmi2EventInfo::default();
                lib.fmi2NewDiscreteStates(c, &mut info)
            }
            Fun::EnterContinuousTimeMode => lib.fmi2EnterContinuousTimeMode(c),
            Fun::CompletedIntegratorStep => {
                let (mut enter, mut terminate) = (0, 0);
                lib.fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut terminate)
            }
            Fun::SetTime => lib.fmi2SetTime(c, t),
            Fun::SetContinuousStates => lib.fmi2SetContinuousStates(c, x.as_ptr(), nx),
            Fun::GetDerivatives => lib.fmi2GetDerivatives(c, x.as_mut_ptr(), nx),
            Fun::GetEventIndicators => lib.fmi2GetEventIndicators(c, x.as_mut_ptr(), nz),
            Fun::GetContinuousStates => lib.fmi2GetContinuousStates(c, x.as_mut_ptr(), nx),
            Fun::GetNominalsOfContinuousStates => {
                lib.fmi2GetNominalsOfContinuousStates(c, x.as_mut_ptr(), nx)
            }
            Fun::SetRealInputDerivatives => lib.fmi2SetRealInputDerivatives(c, &input, 1, &1, &0.0),
            Fun::GetRealOutputDerivatives => {
                let mut dv = 0.0;
                lib.fmi2GetRealOutputDerivatives(c, &output, 1, &1, &mut dv)
            }
            Fun::DoStep => lib.fmi2DoStep(c, t, H, 1),
            Fun::CancelStep => lib.fmi2CancelStep(c),
            Fun::GetStatus => {
                let mut s = FATAL;
                lib.fmi2GetStatus(c, kind, &mut s)
            }
            Fun::GetRealStatus => {
                let mut r = f64::NAN;
                let status = lib.fmi2GetRealStatus(c, kind, &mut r);
                if status == OK {
                    assert_eq!(r, t, "fmi2LastSuccessfulTime");
                }
                status
            }
            Fun::GetIntegerStatus => {
                let mut i = 0;
                lib.fmi2GetIntegerStatus(c, kind, &mut i)
            }
            Fun::GetBooleanStatus => {
                let mut b = -1;
                let status = lib.fmi2GetBooleanStatus(c, kind, &mut b);
                if status == OK {
                    assert_eq!(b, 0, "fmi2Terminated: the FMU never asks to stop");
                }
                status
            }
            Fun::GetStringStatus => {
                let mut s: fmi2String = ptr::null();
                lib.fmi2GetStringStatus(c, kind, &mut s)
            }
        }
    };
    Some(status)
}

/// The expected status of `f` (with status kind `kind`) in `st`, and what its message says.
fn expectation(f: Fun, kind: fmi2StatusKind, st: St) -> (fmi2Status, String) {
    let Some(allowed) = allowed_by_standard(&f.name(), st) else {
        // A Model Exchange function: its table is not this one, and a Co-Simulation instance is
        // never in one of its states.
        return (ERROR, format!("illegal call in state {st:?}"));
    };
    if !allowed {
        return (ERROR, format!("illegal call in state {st:?}"));
    }
    let (status, needle) = match f {
        Fun::GetDirectionalDerivative => (ERROR, "directional derivatives are not provided"),
        Fun::SetRealInputDerivatives => (ERROR, "input derivatives are not used"),
        Fun::GetRealOutputDerivatives => (ERROR, "output derivatives are not provided"),
        Fun::GetRealStatus if kind == fmi2StatusKind_fmi2LastSuccessfulTime => (OK, ""),
        Fun::GetBooleanStatus if kind == fmi2StatusKind_fmi2Terminated => (OK, ""),
        _ if f.is_status() => (DISCARD, "is not provided by this function"),
        _ => (OK, ""),
    };
    (status, needle.into())
}

#[test]
fn every_function_in_every_state() {
    let mut calls = 0usize;
    let mut by_outcome: HashMap<&str, usize> = HashMap::new();
    // The table lists exactly the co-simulation and common functions.
    for f in FUNS {
        let listed = allowed_by_standard(&f.name(), St::Instantiated).is_some();
        assert_eq!(listed, !f.is_model_exchange(), "{f:?}");
    }
    assert_eq!(STANDARD_TABLE.lines().count(), 2 + FUNS.len() - 10);
    for m in models() {
        let donor = Donor::new(&m, &format!("hard-matrix-{}-donor", m.label));
        for st in REACHABLE {
            for f in FUNS {
                for kind in f.kinds() {
                    let name = format!("hard-matrix-{}-{st:?}-{f:?}-{kind}", m.label);
                    let (inst, t) = instance_in(&m, &name, st);
                    let (expected, needle) = expectation(f, kind, st);
                    let fname = f.name();
                    if f == Fun::FreeInstance {
                        // No status to check: it works in every state, and the handle is
                        // not used again.
                        // SAFETY: a live instance of `m`.
                        let r = unsafe { invoke(f, kind, inst.c(), &m, &donor, t, st) };
                        assert!(r.is_none());
                        inst.c.set(ptr::null_mut());
                        assert!(!messages(&name).iter().any(|m| m.level == log::Level::Error
                            && m.text.starts_with("fmi2FreeInstance")),);
                        *by_outcome.entry("void").or_default() += 1;
                    } else {
                        inst.expect(&fname, expected, &needle, || {
                            // SAFETY: a live instance of `m`.
                            unsafe { invoke(f, kind, inst.c(), &m, &donor, t, st) }
                                .expect("a status")
                        });
                        let outcome = match expected {
                            OK => "OK",
                            DISCARD => "Discard",
                            _ if needle.starts_with("illegal call") => "Error (illegal)",
                            _ => "Error (not provided)",
                        };
                        *by_outcome.entry(outcome).or_default() += 1;
                    }
                    calls += 1;
                }
            }
        }
    }
    // 36 functions called once, the 5 status functions with each of the 4 status kinds; in 5
    // states; for every model.
    let per_state = (FUNS.len() - 5) + 5 * STATUS_KINDS.len();
    println!(
        "every_function_in_every_state: {calls} calls ({per_state} per model and state, \
         {} states, {} models): {by_outcome:?}",
        REACHABLE.len(),
        MODELS.len()
    );
    assert_eq!(per_state, 56);
    assert_eq!(calls, MODELS.len() * REACHABLE.len() * per_state);
}

/// The expected status of `f` in `st` of a Model Exchange instance, and what its message
/// says.
fn me_expectation(f: Fun, st: St) -> (fmi2Status, String) {
    if !allowed_by_me_standard(&f.name(), st) {
        return (ERROR, format!("illegal call in state {st:?}"));
    }
    let (status, needle) = match f {
        Fun::GetDirectionalDerivative => (ERROR, "directional derivatives are not provided"),
        // Allowed, but the parameters that made initialization fail (a NaN inertia) are the
        // ones a preview of the model would start from.
        Fun::GetDerivatives
        | Fun::GetEventIndicators
        | Fun::GetContinuousStates
        | Fun::GetNominalsOfContinuousStates
            if st == St::Error =>
        {
            (ERROR, "cannot be computed yet: J_")
        }
        _ => (OK, ""),
    };
    (status, needle.into())
}

#[test]
fn every_function_in_every_state_of_a_model_exchange_instance() {
    let mut calls = 0;
    let mut by_outcome: HashMap<&str, usize> = HashMap::new();
    for m in models() {
        let donor = Donor::new_me(&m, &format!("hard-me-matrix-{}-donor", m.label));
        for st in REACHABLE_ME {
            for f in FUNS {
                let kind = fmi2StatusKind_fmi2LastSuccessfulTime;
                let name = format!("hard-me-matrix-{}-{st:?}-{f:?}", m.label);
                let inst = me_instance_in(&m, &name, st);
                if f == Fun::FreeInstance {
                    // SAFETY: a live instance of `m`, not used again.
                    assert!(unsafe { invoke(f, kind, inst.c(), &m, &donor, 0.0, st) }.is_none());
                    inst.c.set(ptr::null_mut());
                    *by_outcome.entry("void").or_default() += 1;
                } else {
                    let (expected, needle) = me_expectation(f, st);
                    inst.expect(&f.name(), expected, &needle, || {
                        // SAFETY: a live instance of `m`.
                        unsafe { invoke(f, kind, inst.c(), &m, &donor, 0.0, st) }.expect("a status")
                    });
                    let outcome = match expected {
                        OK => "OK",
                        _ if needle.starts_with("illegal call") => "Error (illegal)",
                        _ => "Error (not provided or not computable)",
                    };
                    *by_outcome.entry(outcome).or_default() += 1;
                }
                calls += 1;
            }
        }
    }
    println!(
        "every_function_in_every_state_of_a_model_exchange_instance: {calls} calls: \
         {by_outcome:?}"
    );
    assert_eq!(calls, MODELS.len() * FUNS.len() * REACHABLE_ME.len());
    assert!(by_outcome["OK"] > 100, "{by_outcome:?}");
}

// ---------------------------------------------------------------------------------------------
// 2. NULL and bad arguments

/// The largest array length the FMU accepts (`src/fmi/ffi.rs`).
const MAX_LEN: usize = 1 << 24;

/// The eight getters and setters, called through one untyped buffer.
#[derive(Clone, Copy, Debug)]
enum Access {
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
}

const ACCESSES: [Access; 8] = [
    Access::GetReal,
    Access::GetInteger,
    Access::GetBoolean,
    Access::GetString,
    Access::SetReal,
    Access::SetInteger,
    Access::SetBoolean,
    Access::SetString,
];

impl Access {
    fn name(self) -> String {
        format!("fmi2{self:?}")
    }

    fn base(self) -> BaseType {
        match self {
            Access::GetReal | Access::SetReal => BaseType::Real,
            Access::GetInteger | Access::SetInteger => BaseType::Integer,
            Access::GetBoolean | Access::SetBoolean => BaseType::Boolean,
            Access::GetString | Access::SetString => BaseType::String,
        }
    }

    /// # Safety
    /// `vr` and `value` are NULL or hold the elements the FMU may read or write before it
    /// rejects the call.
    unsafe fn call(
        self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        value: *mut c_void,
    ) -> fmi2Status {
        let lib = lib();
        // SAFETY: the caller's contract.
        unsafe {
            match self {
                Access::GetReal => lib.fmi2GetReal(c, vr, n, value.cast()),
                Access::GetInteger => lib.fmi2GetInteger(c, vr, n, value.cast()),
                Access::GetBoolean => lib.fmi2GetBoolean(c, vr, n, value.cast()),
                Access::GetString => lib.fmi2GetString(c, vr, n, value.cast()),
                Access::SetReal => lib.fmi2SetReal(c, vr, n, value.cast_const().cast()),
                Access::SetInteger => lib.fmi2SetInteger(c, vr, n, value.cast_const().cast()),
                Access::SetBoolean => lib.fmi2SetBoolean(c, vr, n, value.cast_const().cast()),
                Access::SetString => lib.fmi2SetString(c, vr, n, value.cast_const().cast()),
            }
        }
    }
}

/// A short buffer (two elements of any of the FMI value types) for "valid pointer, huge
/// length" cases: the FMU must reject the length before touching it.
#[repr(C, align(8))]
struct Short([u64; 2]);

#[test]
#[expect(
    clippy::undocumented_unsafe_blocks,
    reason = "some 60 cases of one kind, each group under one SAFETY (closures below) comment"
)]
fn null_and_bad_arguments_for_every_pointer_argument() {
    let lib = lib();
    let mut cases = 0usize;
    let huge = [usize::MAX, 1 << 40, MAX_LEN + 1];
    for m in models() {
        let p = |s: &str| format!("hard-args-{}-{s}", m.label);
        let inst = Inst::new(&m, &p("main"));
        inst.init();
        assert_eq!(inst.step(0.0, H), OK);
        let c = inst.c();
        let mut case =
            |function: &str, expected: fmi2Status, needle: &str, call: &dyn Fn() -> fmi2Status| {
                inst.expect(function, expected, needle, call);
                cases += 1;
            };

        // Getters and setters: (vr, nvr, value).
        for a in ACCESSES {
            let f = a.name();
            let mut short = Short([0; 2]);
            let buf: *mut c_void = ptr::from_mut(&mut short).cast();
            // A value reference of the function's type where one exists (String: none).
            let good = match a.base() {
                BaseType::Real => m.input,
                BaseType::Integer => m.int_output,
                BaseType::Boolean => m.bool_output,
                BaseType::String => m.input,
            };
            let vrs = [good, good];
            let vp = vrs.as_ptr();
            // SAFETY (closures below): NULL or two-element buffers, with lengths the FMU
            // must reject before reading past them.
            case(&f, ERROR, "vr is NULL but its length is 1", &|| unsafe {
                a.call(c, ptr::null(), 1, buf)
            });
            case(&f, ERROR, "value is NULL but its length is 2", &|| unsafe {
                a.call(c, vp, 2, ptr::null_mut())
            });
            case(&f, OK, "", &|| unsafe {
                a.call(c, ptr::null(), 0, ptr::null_mut())
            });
            case(&f, OK, "", &|| unsafe { a.call(c, vp, 0, buf) });
            for n in huge {
                let needle = format!("vr has length {n}, more than the limit {MAX_LEN}");
                case(&f, ERROR, &needle, &|| unsafe {
                    a.call(c, ptr::null(), n, ptr::null_mut())
                });
                case(&f, ERROR, &needle, &|| unsafe { a.call(c, vp, n, buf) });
                case(&f, ERROR, &needle, &|| unsafe {
                    a.call(c, vp, n, ptr::null_mut())
                });
            }
            // Unknown value references: the first past the end, and u32::MAX.
            for bad in [m.count, u32::MAX] {
                let needle = format!("value reference {bad} does not exist");
                let bad_vrs = [bad];
                let bp = bad_vrs.as_ptr();
                case(&f, ERROR, &needle, &|| unsafe { a.call(c, bp, 1, buf) });
            }
            // A value reference of another type.
            let (other, other_type) = match a.base() {
                BaseType::Real => (m.int_output, "Integer"),
                _ => (m.output, "Real"),
            };
            let needle = format!("value reference {other} is ");
            let wrong = [other];
            case(&f, ERROR, &needle, &|| unsafe {
                a.call(c, wrong.as_ptr(), 1, buf)
            });
            let needle = format!("a variable of type {other_type}");
            case(&f, ERROR, &needle, &|| unsafe {
                a.call(c, wrong.as_ptr(), 1, buf)
            });
        }

        // fmi2SetDebugLogging: (nCategories, categories).
        let f = "fmi2SetDebugLogging";
        let cats = [c"logEvents".as_ptr(), c"logAll".as_ptr()];
        let cp = cats.as_ptr();
        // SAFETY (closures below): as above.
        case(
            f,
            ERROR,
            "categories is NULL but its length is 1",
            &|| unsafe { lib.fmi2SetDebugLogging(c, 1, 1, ptr::null()) },
        );
        case(f, OK, "", &|| unsafe {
            lib.fmi2SetDebugLogging(c, 1, 0, ptr::null())
        });
        case(f, OK, "", &|| unsafe {
            lib.fmi2SetDebugLogging(c, 0, 0, cp)
        });
        for n in huge {
            let needle = format!("categories has length {n}, more than the limit {MAX_LEN}");
            case(f, ERROR, &needle, &|| unsafe {
                lib.fmi2SetDebugLogging(c, 1, n, ptr::null())
            });
            case(f, ERROR, &needle, &|| unsafe {
                lib.fmi2SetDebugLogging(c, 1, n, cp)
            });
        }
        let with_null = [ptr::null(), c"logAll".as_ptr()];
        case(f, ERROR, "categories[0] is NULL", &|| unsafe {
            lib.fmi2SetDebugLogging(c, 1, 2, with_null.as_ptr())
        });

        // FMU state functions. Bad handles that the FMU can recognise: NULL, and a handle of
        // the other kind (an instance passed as a state).
        let donor = Donor::new(&m, &p("donor"));
        let other = Inst::new(&m, &p("other"));
        let not_a_state: fmi2FMUstate = other.c();
        let state = donor.state;
        let bytes = &donor.bytes;
        let size = bytes.len();
        let not_ours = "is not an FMU state of this FMU";

        let f = "fmi2GetFMUstate";
        case(f, ERROR, "FMUstate is NULL", &|| unsafe {
            lib.fmi2GetFMUstate(c, ptr::null_mut())
        });
        let mut slot = not_a_state;
        let sp = ptr::from_mut(&mut slot);
        case(f, ERROR, &format!("*FMUstate {not_ours}"), &|| unsafe {
            lib.fmi2GetFMUstate(c, sp)
        });
        assert_eq!(slot, not_a_state, "left as it was");

        let f = "fmi2SetFMUstate";
        case(f, ERROR, "FMUstate is NULL", &|| unsafe {
            lib.fmi2SetFMUstate(c, ptr::null_mut())
        });
        case(f, ERROR, &format!("FMUstate {not_ours}"), &|| unsafe {
            lib.fmi2SetFMUstate(c, not_a_state)
        });

        let f = "fmi2FreeFMUstate";
        case(f, ERROR, "FMUstate is NULL", &|| unsafe {
            lib.fmi2FreeFMUstate(c, ptr::null_mut())
        });
        let mut null_slot: fmi2FMUstate = ptr::null_mut();
        let np = ptr::from_mut(&mut null_slot);
        case(f, OK, "", &|| unsafe { lib.fmi2FreeFMUstate(c, np) });
        let mut slot = not_a_state;
        let sp = ptr::from_mut(&mut slot);
        case(f, ERROR, &format!("*FMUstate {not_ours}"), &|| unsafe {
            lib.fmi2FreeFMUstate(c, sp)
        });
        assert_eq!(slot, not_a_state, "left as it was");

        let f = "fmi2SerializedFMUstateSize";
        let mut n_out = 0usize;
        let np = ptr::from_mut(&mut n_out);
        case(f, ERROR, "FMUstate is NULL", &|| unsafe {
            lib.fmi2SerializedFMUstateSize(c, ptr::null_mut(), np)
        });
        case(f, ERROR, "size is NULL", &|| unsafe {
            lib.fmi2SerializedFMUstateSize(c, state, ptr::null_mut())
        });
        case(f, ERROR, &format!("FMUstate {not_ours}"), &|| unsafe {
            lib.fmi2SerializedFMUstateSize(c, not_a_state, np)
        });

        let f = "fmi2SerializeFMUstate";
        let mut out = vec![0 as fmi2Byte; size];
        let op = out.as_mut_ptr();
        let mut short = Short([0; 2]);
        let shortp: *mut fmi2Byte = ptr::from_mut(&mut short).cast();
        case(f, ERROR, "FMUstate is NULL", &|| unsafe {
            lib.fmi2SerializeFMUstate(c, ptr::null_mut(), op, size)
        });
        case(f, ERROR, &format!("FMUstate {not_ours}"), &|| unsafe {
            lib.fmi2SerializeFMUstate(c, not_a_state, op, size)
        });
        case(
            f,
            ERROR,
            &format!("serializedState is NULL but its length is {size}"),
            &|| unsafe { lib.fmi2SerializeFMUstate(c, state, ptr::null_mut(), size) },
        );
        case(f, ERROR, "size = 0 is too small", &|| unsafe {
            lib.fmi2SerializeFMUstate(c, state, ptr::null_mut(), 0)
        });
        case(f, ERROR, "size = 16 is too small", &|| unsafe {
            lib.fmi2SerializeFMUstate(c, state, shortp, 16)
        });
        for n in huge {
            let needle = format!("serializedState has length {n}, more than the limit");
            case(f, ERROR, &needle, &|| unsafe {
                lib.fmi2SerializeFMUstate(c, state, ptr::null_mut(), n)
            });
            case(f, ERROR, &needle, &|| unsafe {
                lib.fmi2SerializeFMUstate(c, state, shortp, n)
            });
        }
        assert_eq!(short.0, [0; 2], "nothing written into the short buffer");
        assert!(out.iter().all(|b| *b == 0), "nothing written on errors");

        let f = "fmi2DeSerializeFMUstate";
        let bp = bytes.as_ptr();
        let mut s: fmi2FMUstate = ptr::null_mut();
        let sp = ptr::from_mut(&mut s);
        case(f, ERROR, "FMUstate is NULL", &|| unsafe {
            lib.fmi2DeSerializeFMUstate(c, bp, size, ptr::null_mut())
        });
        case(
            f,
            ERROR,
            &format!("serializedState is NULL but its length is {size}"),
            &|| unsafe { lib.fmi2DeSerializeFMUstate(c, ptr::null(), size, sp) },
        );
        case(f, ERROR, "the serialized state is rejected", &|| unsafe {
            lib.fmi2DeSerializeFMUstate(c, ptr::null(), 0, sp)
        });
        for n in huge {
            let needle = format!("serializedState has length {n}, more than the limit");
            case(f, ERROR, &needle, &|| unsafe {
                lib.fmi2DeSerializeFMUstate(c, ptr::null(), n, sp)
            });
            case(f, ERROR, &needle, &|| unsafe {
                lib.fmi2DeSerializeFMUstate(c, shortp.cast_const(), n, sp)
            });
        }
        let garbage: Vec<fmi2Byte> = (0..size).map(|i| (i * 7 % 251) as u8 as fmi2Byte).collect();
        case(f, ERROR, "the serialized state is rejected", &|| unsafe {
            lib.fmi2DeSerializeFMUstate(c, garbage.as_ptr(), size, sp)
        });
        assert!(s.is_null(), "no state on errors");
        let mut slot = not_a_state;
        let slotp = ptr::from_mut(&mut slot);
        case(f, ERROR, &format!("*FMUstate {not_ours}"), &|| unsafe {
            lib.fmi2DeSerializeFMUstate(c, bp, size, slotp)
        });

        // Status functions: value NULL, and kinds that are no fmi2StatusKind.
        let kind = fmi2StatusKind_fmi2LastSuccessfulTime;
        // SAFETY (closures below): NULL or one-element buffers.
        case("fmi2GetStatus", ERROR, "value is NULL", &|| unsafe {
            lib.fmi2GetStatus(c, kind, ptr::null_mut())
        });
        case("fmi2GetRealStatus", ERROR, "value is NULL", &|| unsafe {
            lib.fmi2GetRealStatus(c, kind, ptr::null_mut())
        });
        case("fmi2GetIntegerStatus", ERROR, "value is NULL", &|| unsafe {
            lib.fmi2GetIntegerStatus(c, kind, ptr::null_mut())
        });
        case("fmi2GetBooleanStatus", ERROR, "value is NULL", &|| unsafe {
            lib.fmi2GetBooleanStatus(c, fmi2StatusKind_fmi2Terminated, ptr::null_mut())
        });
        case("fmi2GetStringStatus", ERROR, "value is NULL", &|| unsafe {
            lib.fmi2GetStringStatus(c, kind, ptr::null_mut())
        });
        for bad in [4, 99, u32::MAX] {
            let needle = format!("status kind {bad} (not an fmi2StatusKind)");
            let mut short = Short([0; 2]);
            let v: *mut c_void = ptr::from_mut(&mut short).cast();
            case("fmi2GetStatus", DISCARD, &needle, &|| unsafe {
                lib.fmi2GetStatus(c, bad, v.cast())
            });
            case("fmi2GetRealStatus", DISCARD, &needle, &|| unsafe {
                lib.fmi2GetRealStatus(c, bad, v.cast())
            });
            case("fmi2GetIntegerStatus", DISCARD, &needle, &|| unsafe {
                lib.fmi2GetIntegerStatus(c, bad, v.cast())
            });
            case("fmi2GetBooleanStatus", DISCARD, &needle, &|| unsafe {
                lib.fmi2GetBooleanStatus(c, bad, v.cast())
            });
            case("fmi2GetStringStatus", DISCARD, &needle, &|| unsafe {
                lib.fmi2GetStringStatus(c, bad, v.cast())
            });
        }

        // Functions of capabilities the FMU does not have: errors whatever the arguments,
        // nothing read or written.
        // SAFETY (closures below): the FMU must not touch the NULL or short arrays.
        for n in huge {
            case(
                "fmi2GetDirectionalDerivative",
                ERROR,
                "directional derivatives are not provided",
                &|| unsafe {
                    lib.fmi2GetDirectionalDerivative(
                        c,
                        ptr::null(),
                        n,
                        ptr::null(),
                        n,
                        ptr::null(),
                        ptr::null_mut(),
                    )
                },
            );
            case(
                "fmi2SetRealInputDerivatives",
                ERROR,
                "input derivatives are not used",
                &|| unsafe {
                    lib.fmi2SetRealInputDerivatives(c, ptr::null(), n, ptr::null(), ptr::null())
                },
            );
            case(
                "fmi2GetRealOutputDerivatives",
                ERROR,
                "output derivatives are not provided",
                &|| unsafe {
                    lib.fmi2GetRealOutputDerivatives(
                        c,
                        ptr::null(),
                        n,
                        ptr::null(),
                        ptr::null_mut(),
                    )
                },
            );
            let me = "illegal call in state";
            case("fmi2SetContinuousStates", ERROR, me, &|| unsafe {
                lib.fmi2SetContinuousStates(c, ptr::null(), n)
            });
            case("fmi2GetDerivatives", ERROR, me, &|| unsafe {
                lib.fmi2GetDerivatives(c, ptr::null_mut(), n)
            });
            case("fmi2GetEventIndicators", ERROR, me, &|| unsafe {
                lib.fmi2GetEventIndicators(c, ptr::null_mut(), n)
            });
            case("fmi2GetContinuousStates", ERROR, me, &|| unsafe {
                lib.fmi2GetContinuousStates(c, ptr::null_mut(), n)
            });
            case("fmi2GetNominalsOfContinuousStates", ERROR, me, &|| unsafe {
                lib.fmi2GetNominalsOfContinuousStates(c, ptr::null_mut(), n)
            });
        }
        let me = "illegal call in state";
        case("fmi2NewDiscreteStates", ERROR, me, &|| unsafe {
            lib.fmi2NewDiscreteStates(c, ptr::null_mut())
        });
        case("fmi2CompletedIntegratorStep", ERROR, me, &|| unsafe {
            lib.fmi2CompletedIntegratorStep(c, 1, ptr::null_mut(), ptr::null_mut())
        });

        // None of this broke the instance: it steps on from where it was.
        assert_eq!(inst.step(H, H), OK, "{:?}", inst.texts());
        let (status, _) = inst.get_reals(&m.outputs(BaseType::Real));
        assert_eq!(status, OK);

        // A handle of the other kind passed as the instance (an FMU state): every function
        // says fmi2Error, nothing crashes (there is no instance to log through).
        for f in FUNS {
            for kind in f.kinds() {
                // SAFETY: a live FMU state, which the FMU must recognise as no instance.
                let r = unsafe { invoke(f, kind, state.cast(), &m, &donor, H, St::StepComplete) };
                if let Some(r) = r {
                    assert_eq!(r, ERROR, "{f:?} with an FMU state as the instance");
                }
                cases += 1;
            }
        }
        drop(other);
    }

    // A state of another model: recognised and refused by every state function but
    // fmi2FreeFMUstate (which frees any state of this library); every model with the state of
    // every other.
    let models = models();
    let donors: Vec<Donor> = models
        .iter()
        .map(|m| Donor::new(m, &format!("hard-args-cross-{}-donor", m.label)))
        .collect();
    let pairs = (0..models.len()).flat_map(|i| (0..models.len()).map(move |j| (i, j)));
    for (m, foreign, other) in pairs
        .filter(|(i, j)| i != j)
        .map(|(i, j)| (&models[i], &donors[j], &models[j].label))
    {
        let inst = Inst::new(m, &format!("hard-args-cross-{}-{other}", m.label));
        inst.init();
        let c = inst.c();
        let another = "a state of another model";
        let mut slot = foreign.fresh();
        let sp = ptr::from_mut(&mut slot);
        let mut case = |function: &str, needle: &str, call: &dyn Fn() -> fmi2Status| {
            inst.expect(function, ERROR, needle, call);
            cases += 1;
        };
        // SAFETY (closures below): a live instance, live states, buffers of the given sizes.
        case("fmi2GetFMUstate", another, &|| unsafe {
            lib.fmi2GetFMUstate(c, sp)
        });
        case("fmi2SetFMUstate", another, &|| unsafe {
            lib.fmi2SetFMUstate(c, foreign.state)
        });
        let mut size = 0;
        let zp = ptr::from_mut(&mut size);
        case("fmi2SerializedFMUstateSize", another, &|| unsafe {
            lib.fmi2SerializedFMUstateSize(c, foreign.state, zp)
        });
        let mut out = vec![0; foreign.bytes.len()];
        let op = out.as_mut_ptr();
        let n = out.len();
        case("fmi2SerializeFMUstate", another, &|| unsafe {
            lib.fmi2SerializeFMUstate(c, foreign.state, op, n)
        });
        let mut s: fmi2FMUstate = ptr::null_mut();
        let np = ptr::from_mut(&mut s);
        case(
            "fmi2DeSerializeFMUstate",
            "it belongs to the model with GUID",
            &|| unsafe {
                lib.fmi2DeSerializeFMUstate(c, foreign.bytes.as_ptr(), foreign.bytes.len(), np)
            },
        );
        assert!(s.is_null());
        foreign.free(slot);
        assert_eq!(inst.step(0.0, H), OK, "{:?}", inst.texts());
    }
    println!("null_and_bad_arguments_for_every_pointer_argument: {cases} cases");
}

// ---------------------------------------------------------------------------------------------
// 3. Strings

/// Strings that break printf-style, ASCII-only or fixed-buffer code, tagged to be unique.
fn nasty_strings(tag: &str) -> Vec<(&'static str, CString)> {
    let c = |s: String| CString::new(s).expect("no NUL");
    let invalid = [
        format!("{tag} ").as_bytes(),
        b"\xff\xfe\xc3\x28 %s \xe2\x82",
    ]
    .concat();
    vec![
        ("percent", c(format!("{tag} %s %n %% %x %p %"))),
        ("non-ASCII", c(format!("{tag} Kupplung-äöü-离合器"))),
        ("invalid UTF-8", CString::new(invalid).expect("no NUL")),
        // 9 bytes a repetition, about 100 kB.
        ("100 kB", c(format!("{tag} {}", "%s-ä-离".repeat(11_200)))),
    ]
}

#[test]
fn strings_with_percent_signs_and_non_ascii() {
    let mut cases = 0usize;
    for m in models() {
        for with_logger in [true, false] {
            let tag = format!(
                "hard-str-{}-{}",
                m.label,
                if with_logger { "log" } else { "nolog" }
            );

            // Instance names.
            for (what, name) in nasty_strings(&format!("{tag}-name")) {
                let utf8 = name.to_str().ok().map(str::to_owned);
                let inst = Inst::try_raw(name, &m.guid, with_logger, true);
                cases += 1;
                let Some(utf8) = utf8 else {
                    // Not valid UTF-8: refused with a message (under a neutral name).
                    assert!(inst.is_none(), "{tag}: {what} instance name accepted");
                    if with_logger {
                        assert_error_logged(
                            "fmi2Instantiate",
                            "fmi2Instantiate",
                            "instanceName is not valid UTF-8",
                        );
                    }
                    continue;
                };
                let inst = inst.unwrap_or_else(|| panic!("{tag}: {what} instance name refused"));
                assert_eq!(inst.name, utf8);
                let needle = "illegal call in state Instantiated";
                if with_logger {
                    inst.expect("fmi2DoStep", ERROR, needle, || inst.step(0.0, H));
                } else {
                    assert_eq!(inst.step(0.0, H), ERROR);
                }
                // The name as a category name: quoted back intact.
                let cats = [inst._cname.as_ptr()];
                // SAFETY: a live instance and a one-element list.
                let set = || unsafe { lib().fmi2SetDebugLogging(inst.c(), 1, 1, cats.as_ptr()) };
                if with_logger {
                    let needle = format!("categories contains \"{utf8}\", which is not");
                    inst.expect("fmi2SetDebugLogging", ERROR, &needle, set);
                } else {
                    assert_eq!(set(), ERROR);
                }
                inst.init();
                for i in 0..3 {
                    assert_eq!(inst.step(f64::from(i) * H, H), OK);
                }
                assert_eq!(inst.terminate(), OK);
                let all = inst.messages();
                if with_logger {
                    // logAll is on: every call was logged, under the exact name.
                    assert!(all.len() > 5, "{tag}: {what}: {} messages", all.len());
                } else {
                    assert!(all.is_empty(), "no logger, no messages");
                }
                cases += 1;
            }

            // Category names, on an ordinary instance.
            let name = CString::new(format!("{tag}-categories")).unwrap();
            let inst = Inst::try_raw(name, &m.guid, with_logger, false).expect("instantiated");
            for (what, category) in nasty_strings("category") {
                for list in [
                    vec![category.as_ptr()],
                    vec![c"logEvents".as_ptr(), category.as_ptr()],
                ] {
                    // SAFETY: a live instance and a list of the given length.
                    let set = || unsafe {
                        lib().fmi2SetDebugLogging(inst.c(), 1, list.len(), list.as_ptr())
                    };
                    if !with_logger {
                        assert_eq!(set(), ERROR, "{what}");
                    } else if let Ok(text) = category.to_str() {
                        let needle = format!("categories contains \"{text}\", which is not");
                        inst.expect("fmi2SetDebugLogging", ERROR, &needle, set);
                    } else {
                        let needle = "categories entry is not valid UTF-8";
                        inst.expect("fmi2SetDebugLogging", ERROR, needle, set);
                    }
                    cases += 1;
                }
            }
            // The instance works on.
            inst.init();
            assert_eq!(inst.step(0.0, H), OK);
            if !with_logger {
                assert!(inst.messages().is_empty());
            }

            // GUIDs: refused with a message quoting them (invalid UTF-8: saying so).
            for (what, guid) in nasty_strings("guid") {
                let name = CString::new(format!("{tag}-guid-{what}")).unwrap();
                let shown = name.to_str().unwrap().to_owned();
                assert!(
                    Inst::try_raw(name, &guid, with_logger, true).is_none(),
                    "{what}"
                );
                if with_logger {
                    let needle = match guid.to_str() {
                        Ok(g) => format!("fmuGUID = \"{g}\" does not match"),
                        Err(_) => "fmuGUID is not valid UTF-8".to_owned(),
                    };
                    assert_error_logged(&shown, "fmi2Instantiate", &needle);
                } else {
                    assert!(messages(&shown).is_empty());
                }
                cases += 1;
            }

            // Resource locations: the FMU has no resources, so every one is accepted, and the
            // logAll message quoting it comes back intact.
            let mut locations: Vec<(String, Option<CString>)> = [
                "file:///tmp/x",
                "file:/tmp/x",
                "file://host/x",
                "http://example.com",
                "%%%",
                "",
                "file:///tmp/clutch%20fmu/%C3%A4%25s/resources/",
                "file:///tmp/Kupplung-äöü-离合器/resources",
                "%s%n%s%n",
            ]
            .into_iter()
            .map(|l| (l.to_owned(), Some(CString::new(l).unwrap())))
            .collect();
            locations.insert(0, ("NULL".to_owned(), None));
            for (what, s) in nasty_strings("file:///tmp/nasty") {
                locations.push((what.to_owned(), Some(s)));
            }
            for (i, (what, location)) in locations.iter().enumerate() {
                let name = CString::new(format!("{tag}-resources-{i}")).unwrap();
                let shown = name.to_str().unwrap().to_owned();
                let inst = Inst::try_at(name, &m.guid, location.as_deref(), with_logger, true)
                    .unwrap_or_else(|| {
                        panic!(
                            "{tag}: resource location {what} refused: {:?}",
                            messages(&shown)
                        )
                    });
                if with_logger && let Some(text) = location.as_ref().and_then(|l| l.to_str().ok()) {
                    assert_logged(
                        &shown,
                        &format!("fmi2Instantiate: fmuResourceLocation = {text} (not used)"),
                    );
                }
                inst.init();
                assert_eq!(inst.step(0.0, H), OK);
                if !with_logger {
                    assert!(inst.messages().is_empty());
                }
                cases += 1;
            }
        }
    }
    println!("strings_with_percent_signs_and_non_ascii: {cases} cases");
}

// ---------------------------------------------------------------------------------------------
// 4. Extreme parameters and inputs

const EXTREME_REALS: [f64; 8] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e308,
    -1e308,
    0.0,
    -1.0,
    5e-324,
];
const EXTREME_INTEGERS: [i32; 5] = [i32::MIN, -1, 0, 99, i32::MAX];
const EXTREME_STEPS: usize = 20;

/// One (variable, value) case: set before initialization, or (inputs and tunable parameters)
/// in StepComplete after it.
struct Extreme {
    model: usize,
    variable: String,
    vr: u32,
    input: bool,
    value: Value,
    after_init: bool,
}

impl Extreme {
    /// A NaN or infinite input, which fmi2DoStep (or fmi2ExitInitializationMode) must refuse.
    fn bad_input(&self) -> Option<f64> {
        match self.value {
            Value::Real(x) if self.input && !x.is_finite() => Some(x),
            _ => None,
        }
    }

    fn setter(&self) -> &'static str {
        match self.value {
            Value::Real(_) => "fmi2SetReal",
            Value::Integer(_) => "fmi2SetInteger",
            Value::Boolean(_) => "fmi2SetBoolean",
        }
    }
}

/// Where a case ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Fate {
    RejectedAtSet,
    RejectedAtInit,
    RejectedAtStep,
    /// All steps done; whether every Real output is finite at the end.
    RanThrough {
        finite: bool,
    },
}

fn extreme_cases(models: &[ModelInfo]) -> Vec<Extreme> {
    let mut cases = Vec::new();
    for (i, m) in models.iter().enumerate() {
        for s in &m.scalars {
            let input = s.meta.causality == Causality::Input;
            if !input && s.meta.causality != Causality::Parameter {
                continue;
            }
            let tunable = input || s.meta.variability == Variability::Tunable;
            let values: Vec<Value> = match s.meta.kind.base_type() {
                BaseType::Real => EXTREME_REALS.iter().map(|x| Value::Real(*x)).collect(),
                BaseType::Integer => EXTREME_INTEGERS
                    .iter()
                    .map(|x| Value::Integer(*x))
                    .collect(),
                BaseType::Boolean => vec![Value::Boolean(false), Value::Boolean(true)],
                BaseType::String => unreachable!("no String variables"),
            };
            for value in values {
                for after_init in [false, true] {
                    if after_init && !tunable {
                        continue;
                    }
                    cases.push(Extreme {
                        model: i,
                        variable: s.name.clone(),
                        vr: s.value_reference,
                        input,
                        value,
                        after_init,
                    });
                }
            }
        }
    }
    cases
}

/// Checks that `status` is no fmi2Fatal and, if fmi2Error, that `function` logged why (and
/// named the bad input, if any); true if it is an error.
fn refused(inst: &Inst, before: usize, function: &str, status: fmi2Status, case: &Extreme) -> bool {
    let what = format!("{} = {:?} ({})", case.variable, case.value, inst.name);
    assert_ne!(
        status,
        FATAL,
        "{function}: fmi2Fatal for {what}: {:?}",
        inst.texts()
    );
    if status != ERROR {
        assert!(
            status == OK || status == WARNING,
            "{function}: status {status} for {what}: {:?}",
            inst.texts()
        );
        return false;
    }
    let new = inst.messages().split_off(before);
    let prefix = format!("{function}: ");
    assert!(
        new.iter()
            .any(|m| m.level == log::Level::Error && m.text.starts_with(&prefix)),
        "{function} failed without an error message for {what}: {:?}",
        new.iter().map(|m| &m.text).collect::<Vec<_>>()
    );
    if let Some(x) = case.bad_input()
        && function != case.setter()
    {
        let needle = format!("input {} is {x}", case.variable);
        assert!(
            new.iter().any(|m| m.text.contains(&needle)),
            "{function}: the message does not name the input ({needle:?}): {:?}",
            new.iter().map(|m| &m.text).collect::<Vec<_>>()
        );
    }
    true
}

fn run_extreme(m: &ModelInfo, case: &Extreme, name: &str) -> Fate {
    let inst = Inst::new(m, name);
    let outputs = m.outputs(BaseType::Real);
    let readable = |inst: &Inst| {
        let (status, _) = inst.get_reals(&outputs);
        assert_eq!(
            status,
            OK,
            "{name}: outputs readable after an error: {:?}",
            inst.texts()
        );
    };
    let set = |inst: &Inst| {
        let before = inst.messages().len();
        let status = inst.set(case.vr, case.value);
        refused(inst, before, case.setter(), status, case)
    };
    // Before initialization every parameter and input takes any value: invalid ones are
    // refused by fmi2ExitInitializationMode (docs/design/interface.md).
    assert!(
        case.after_init || !set(&inst),
        "{name}: {} refused {} = {:?} before initialization",
        case.setter(),
        case.variable,
        case.value
    );
    assert_eq!(inst.setup(), OK);
    assert_eq!(inst.enter(), OK);
    let before = inst.messages().len();
    let status = inst.exit();
    if refused(&inst, before, "fmi2ExitInitializationMode", status, case) {
        readable(&inst);
        return Fate::RejectedAtInit;
    }
    assert!(
        case.after_init || case.bad_input().is_none(),
        "{name}: a non-finite input passed fmi2ExitInitializationMode"
    );
    if case.after_init && set(&inst) {
        readable(&inst);
        return Fate::RejectedAtSet;
    }
    let mut t = 0.0;
    for i in 0..EXTREME_STEPS {
        let before = inst.messages().len();
        let status = inst.step(t, H);
        if refused(&inst, before, "fmi2DoStep", status, case) {
            readable(&inst);
            return Fate::RejectedAtStep;
        }
        assert!(
            i > 0 || case.bad_input().is_none(),
            "{name}: a non-finite input passed fmi2DoStep"
        );
        t += H;
    }
    let (status, values) = inst.get_reals(&outputs);
    assert_eq!(status, OK);
    Fate::RanThrough {
        finite: values.iter().all(|v| v.is_finite()),
    }
}

#[test]
fn extreme_parameters_and_inputs() {
    let models = models();
    let cases = extreme_cases(&models);
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(Vec::new());
    let workers = std::thread::available_parallelism().map_or(2, |n| n.get().min(8));
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(case) = cases.get(i) else { break };
                    let m = &models[case.model];
                    let name = format!("hard-extreme-{}-{i}", m.label);
                    let fate = run_extreme(m, case, &name);
                    results.lock().unwrap().push((i, fate));
                }
            });
        }
    });
    let mut results = results.into_inner().unwrap();
    results.sort_by_key(|(i, _)| *i);
    assert_eq!(results.len(), cases.len());
    let count = |f: &dyn Fn(Fate) -> bool| results.iter().filter(|(_, fate)| f(*fate)).count();
    let at_set = count(&|f| f == Fate::RejectedAtSet);
    let at_init = count(&|f| f == Fate::RejectedAtInit);
    let at_step = count(&|f| f == Fate::RejectedAtStep);
    let through = count(&|f| matches!(f, Fate::RanThrough { .. }));
    // A run that "ran through" (every fmi2DoStep returned fmi2OK) must end with finite
    // outputs: a step that overflows is an error (`a_step_that_overflows_is_an_error_...`).
    let not_finite = count(&|f| f == Fate::RanThrough { finite: false });
    println!(
        "extreme_parameters_and_inputs: {} (variable, value) cases ({workers} threads): {at_set} rejected when set, {at_init} at initialization, {at_step} at a \
         step, {through} ran through {EXTREME_STEPS} steps ({not_finite} of them with \
         non-finite outputs)",
        cases.len()
    );
    for (i, _) in results
        .iter()
        .filter(|(_, f)| *f == Fate::RanThrough { finite: false })
        .take(40)
    {
        let c = &cases[*i];
        println!(
            "  non-finite outputs: {} {} = {:?}{}",
            models[c.model].label,
            c.variable,
            c.value,
            if c.after_init { " (after init)" } else { "" }
        );
    }
    assert_eq!(at_set + at_init + at_step + through, cases.len());
    assert_eq!(not_finite, 0, "a step that overflows must be an error");
}

// Found by `extreme_parameters_and_inputs` and fixed: a step that makes the state NaN or
// infinite (a finite but huge input such as Cone tau_B, tau_F or N = 1e308 or Dog tau_R =
// +-1e308; parameter values that pass the initialization checks, such as Cone J_B = 5e-324,
// d_o = 1e308, alpha = 5e-324, c_visc = 1e308 also as a tunable change, Dog J_R = 1e308; Cone
// w_B_start = 1e308) used to return fmi2OK with NaN outputs. It now fails with fmi2Error and a
// message naming the output, and the instance stays at its last good time.
#[test]
fn a_step_that_overflows_is_an_error_with_a_message() {
    let (cone, dog) = (ModelInfo::named("Cone"), ModelInfo::named("Dog"));
    let cases: [(&ModelInfo, &str, f64, bool); 6] = [
        (&cone, "tau_B", 1e308, false),
        (&cone, "J_B", 5e-324, false),
        (&cone, "c_visc", 1e308, true),
        (&cone, "w_B_start", 1e308, false),
        (&dog, "tau_R", 1e308, false),
        (&dog, "J_R", 1e308, false),
    ];
    let mut failures = Vec::new();
    for (m, variable, value, after_init) in cases {
        let name = format!("hard-finding-nan-{}-{variable}", m.label);
        let inst = Inst::new(m, &name);
        let set = || inst.set(m.vr(variable), Value::Real(value));
        if !after_init {
            assert_eq!(set(), OK);
        }
        assert_eq!(inst.setup(), OK);
        assert_eq!(inst.enter(), OK);
        if inst.exit() != OK {
            continue; // refused at initialization: fine
        }
        if after_init && set() != OK {
            continue; // refused as a tunable change: fine
        }
        let status = inst.step(0.0, H);
        let outputs = m.outputs(BaseType::Real);
        let (_, values) = inst.get_reals(&outputs);
        let bad: Vec<String> = outputs
            .iter()
            .zip(&values)
            .filter(|(_, v)| !v.is_finite())
            .map(|(vr, v)| format!("{} = {v}", m.scalars[*vr as usize].name))
            .collect();
        if status != ERROR && !bad.is_empty() {
            failures.push(format!(
                "{} {variable} = {value:e}: fmi2DoStep returned {status} with {bad:?}",
                m.label
            ));
        }
        if status == ERROR {
            assert_error_logged(&name, "fmi2DoStep", "became");
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

// ---------------------------------------------------------------------------------------------
// 5. Many instances, threads

const RUN_STEPS: usize = 200;
use clutch_fmu::variables::units::RAD_S_PER_RPM;

/// One run: a model (its index in [`MODELS`]) and the values set before initialization.
struct RunSpec {
    model: usize,
    set: usize,
    params: &'static [(&'static str, Value)],
}

/// Runs per model.
const RUNS_PER_MODEL: usize = 10;

/// The parameter sets of model `identifier`, used in turn by its runs: five for the Cone and
/// the Dog (each used by two of the ten instances of the model), the defaults alone for a
/// model without sets here.
fn parameter_sets(identifier: &str) -> &'static [&'static [(&'static str, Value)]] {
    match identifier {
        "Cone" => &CONE_SETS,
        "Dog" => &DOG_SETS,
        _ => &[&[]],
    }
}

const CONE_SETS: [&[(&str, Value)]; 5] = [
    &[],
    &[("J_F", Value::Real(0.03)), ("N", Value::Real(150.0))],
    &[("J_B", Value::Real(0.07)), ("tau_B", Value::Real(2.0))],
    &[
        ("mu_kinetic", Value::Real(0.25)),
        ("w_F_start", Value::Real(0.0)),
    ],
    &[("tau_F", Value::Real(-3.0)), ("N", Value::Real(60.0))],
];
const DOG_SETS: [&[(&str, Value)]; 5] = [
    &[],
    &[("J_H", Value::Real(0.02))],
    &[("w_H_start", Value::Real(990.0 * RAD_S_PER_RPM))],
    &[("tau_R", Value::Real(5.0)), ("tau_H", Value::Real(-2.0))],
    &[("torque_transmission_model", Value::Integer(2))],
];

fn run_specs() -> Vec<RunSpec> {
    let mut specs = Vec::new();
    for (model, m) in MODELS.iter().enumerate() {
        let sets = parameter_sets(m.identifier());
        for k in 0..RUNS_PER_MODEL {
            specs.push(RunSpec {
                model,
                set: k % sets.len(),
                params: sets[k % sets.len()],
            });
        }
    }
    specs
}

/// A run in progress: the instance and every output after each step, as bits.
struct Run<'a> {
    m: &'a ModelInfo,
    inst: Inst,
    t: f64,
    samples: Vec<Vec<u64>>,
}

impl<'a> Run<'a> {
    fn start(m: &'a ModelInfo, spec: &RunSpec, name: &str) -> Run<'a> {
        let inst = Inst::new(m, name);
        for (variable, value) in spec.params {
            assert_eq!(inst.set(m.vr(variable), *value), OK, "{name}: {variable}");
        }
        inst.init();
        Run {
            m,
            inst,
            t: 0.0,
            samples: Vec::with_capacity(RUN_STEPS),
        }
    }

    fn step(&mut self) {
        assert_eq!(
            self.inst.step(self.t, H),
            OK,
            "{}: {:?}",
            self.inst.name,
            self.inst.texts()
        );
        self.t += H;
        let (s, reals) = self.inst.get_reals(&self.m.outputs(BaseType::Real));
        assert_eq!(s, OK);
        let (s, ints) = self.inst.get_integers(&self.m.outputs(BaseType::Integer));
        assert_eq!(s, OK);
        let (s, bools) = self.inst.get_booleans(&self.m.outputs(BaseType::Boolean));
        assert_eq!(s, OK);
        let mut row: Vec<u64> = reals.iter().map(|x| x.to_bits()).collect();
        row.extend(ints.iter().map(|i| u64::from(i.cast_unsigned())));
        row.extend(bools.iter().map(|b| u64::from(b.cast_unsigned())));
        self.samples.push(row);
    }
}

fn run_alone(m: &ModelInfo, spec: &RunSpec, name: &str) -> Vec<Vec<u64>> {
    let mut run = Run::start(m, spec, name);
    for _ in 0..RUN_STEPS {
        run.step();
    }
    run.samples
}

#[test]
fn many_instances_of_every_model_and_threads_agree_with_single_runs() {
    let models = models();
    let specs = run_specs();
    assert_eq!(specs.len(), RUNS_PER_MODEL * MODELS.len());
    let label = |i: usize| {
        let s = &specs[i];
        format!("{}-set{}-{i}", models[s.model].label, s.set)
    };

    // Each run alone, one after the other.
    let alone: Vec<Vec<Vec<u64>>> = specs
        .iter()
        .enumerate()
        .map(|(i, s)| {
            run_alone(
                &models[s.model],
                s,
                &format!("hard-many-alone-{}", label(i)),
            )
        })
        .collect();

    // All at once in this thread, interleaved step by step (every other step in the
    // reverse order).
    let mut runs: Vec<Run> = specs
        .iter()
        .enumerate()
        .map(|(i, s)| {
            Run::start(
                &models[s.model],
                s,
                &format!("hard-many-mixed-{}", label(i)),
            )
        })
        .collect();
    for k in 0..RUN_STEPS {
        if k % 2 == 0 {
            runs.iter_mut().for_each(Run::step);
        } else {
            runs.iter_mut().rev().for_each(Run::step);
        }
    }
    let interleaved: Vec<Vec<Vec<u64>>> = runs.into_iter().map(|r| r.samples.clone()).collect();

    // One thread per run, all at once.
    let threaded: Vec<Vec<Vec<u64>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = specs
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let (m, name) = (&models[s.model], format!("hard-many-thread-{}", label(i)));
                scope.spawn(move || run_alone(m, s, &name))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("run thread"))
            .collect()
    });

    for i in 0..specs.len() {
        assert!(
            interleaved[i] == alone[i],
            "{}: interleaved run differs from the run alone",
            label(i)
        );
        assert!(
            threaded[i] == alone[i],
            "{}: threaded run differs from the run alone",
            label(i)
        );
    }
    // The parameter sets matter: runs of different sets differ, runs of one set agree.
    for i in 0..specs.len() {
        for j in 0..i {
            let same = specs[i].model == specs[j].model && specs[i].set == specs[j].set;
            assert_eq!(alone[i] == alone[j], same, "{} vs {}", label(i), label(j));
        }
    }
    println!(
        "many_instances_of_every_model_and_threads_agree_with_single_runs: {} runs of \
         {RUN_STEPS} steps, alone, interleaved and threaded",
        specs.len()
    );
}

// ---------------------------------------------------------------------------------------------
// 6. Bounded work per step (found by the fuzzer, tests/call_sequences.rs)

/// A legal step that would need endless work fails with a message in bounded time: a
/// communication step of 1e300 s (the integrator follows the motion in steps relative to the
/// time; the closed-form motion of fixed friction gets there, beyond what floating point
/// holds), a parameter that makes the model stiff beyond the explicit integrator (c_visc =
/// 1e9 N.m.s/rad: a time constant of 1e-11 s, with a velocity-dependent friction table, which
/// the integrator follows), and an undamped tooth contact over an endless step (the exact
/// solution in pieces of an eighth of a period).
#[test]
fn a_step_that_would_never_end_fails_with_a_message() {
    let (cone, dog) = (ModelInfo::named("Cone"), ModelInfo::named("Dog"));
    type Endless<'a> = (&'a ModelInfo, &'a [(&'a str, Value)], f64, &'a str);
    let table = [
        ("friction_model", Value::Integer(2)),
        ("mu_static", Value::Real(0.45)),
    ];
    let cases: [Endless; 4] = [
        // The speed, w_B0 + a t, is still finite at t = 1e300 s (about 1e303 rad/s); its
        // angle, a t^2 / 2, is not.
        (
            &cone,
            &[("tau_B", Value::Real(100.0))],
            1e300,
            "output phi_B became",
        ),
        (
            &cone,
            &[table[0], table[1], ("c_visc", Value::Real(1e9))],
            0.01,
            "steps did not reach",
        ),
        (
            &dog,
            &[
                ("torque_transmission_model", Value::Integer(3)),
                ("initial_state", Value::Integer(2)),
                ("C_backlash", Value::Real(1e-9)),
                ("w_H_start", Value::Real(1000.0)),
            ],
            1e300,
            "pieces",
        ),
        // Fixed friction with the stiff drag over an endless step: the closed-form motion has
        // no step to shrink and reaches the end, beyond what floating point holds.
        (
            &cone,
            &[("tau_B", Value::Real(100.0)), ("c_visc", Value::Real(1e9))],
            1e300,
            "beyond what the model can compute in floating point",
        ),
    ];
    for (i, (m, values, h, needle)) in cases.into_iter().enumerate() {
        let name = format!("hard-endless-{i}-{}-{h:e}", m.label);
        let inst = Inst::new(m, &name);
        for &(variable, value) in values {
            assert_eq!(inst.set(m.vr(variable), value), OK, "{name} {variable}");
        }
        assert_eq!(inst.setup(), OK);
        assert_eq!(inst.enter(), OK);
        assert_eq!(inst.exit(), OK, "{name}: {:?}", inst.texts());
        assert_eq!(inst.step(0.0, h), ERROR, "{name}");
        assert_error_logged(&name, "fmi2DoStep", needle);
        if h == 1e300 {
            // The step's length or end time in exponent form, not as a 301-digit number.
            assert_error_logged(&name, "fmi2DoStep", "1e300");
            let texts = inst.texts();
            let zeros = "0".repeat(20);
            assert!(
                !texts.iter().any(|t| t.contains(&zeros)),
                "{name}: a message has a run of 20 zeros: {texts:#?}"
            );
        }
        // Its values stay readable.
        let outputs = m.outputs(BaseType::Real);
        assert_eq!(inst.get_reals(&outputs).0, OK);
    }
}
