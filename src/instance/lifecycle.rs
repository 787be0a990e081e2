//! The FMI 2.0 life cycle of an instance, Co-Simulation and Model Exchange: the instance
//! states and the one table of which function may be called in which state (FMI 2.0 section
//! 4.2.4 for Co-Simulation and section 3.2.3 for Model Exchange, the state machines of the
//! calling sequence and their tables of allowed calls). The two interfaces share the states
//! before and after a simulation; each has its own states in between (StepComplete ... for
//! Co-Simulation, EventMode and ContinuousTimeMode for Model Exchange), so that one table
//! serves both: an instance of one interface never is in a state of the other.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::variables::BaseType;

/// States of an FMI 2.0 instance. `StepInProgress` does not occur: steps are synchronous.
/// (The Model Exchange states come last, so that the Co-Simulation states keep their indices
/// in the serialized FMU state.)
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
    /// Model Exchange: discrete states may change (after initialization, at an event).
    EventMode,
    /// Model Exchange: the importer's solver integrates the continuous states.
    ContinuousTimeMode,
}

/// Which FMI 2.0 interface an instance was made for (`fmuType` of `fmi2Instantiate`; part of
/// the serialized FMU state).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Interface {
    CoSimulation = 0,
    ModelExchange = 1,
}

impl Interface {
    /// The state `fmi2ExitInitializationMode` leads to.
    pub fn initialized(self) -> State {
        match self {
            Interface::CoSimulation => State::StepComplete,
            Interface::ModelExchange => State::EventMode,
        }
    }

    /// Whether an instance of this interface can be in `state` (the allowed-call table lists
    /// only these).
    pub fn has(self, state: State) -> bool {
        use State::*;
        match state {
            StepComplete | StepFailed | StepCanceled => self == Interface::CoSimulation,
            EventMode | ContinuousTimeMode => self == Interface::ModelExchange,
            Instantiated | InitializationMode | Terminated | Error | Fatal => true,
        }
    }
}

impl State {
    /// The state's bit in a [`States`] of an instance for `interface`.
    const fn bit(self, interface: Interface) -> u32 {
        1 << (self as u32 + HALF * interface as u32)
    }
}

/// Bits per interface in a [`States`].
const HALF: u32 = 16;

impl fmt::Display for State {
    /// The state's name as the standard writes it (the variant name).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

/// A set of states of an instance of each interface: the low half of the bits for
/// Co-Simulation instances, the high half for Model Exchange ones. A function of one interface
/// has only that half, so that one bit test tells whether a call is allowed in an instance's
/// state (the states before and after a simulation are shared by both interfaces).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct States(u32);

const ALL: [State; 10] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::StepFailed,
    State::StepCanceled,
    State::Terminated,
    State::Error,
    State::Fatal,
    State::EventMode,
    State::ContinuousTimeMode,
];

impl States {
    #[inline(always)]
    pub fn contains(self, s: State, interface: Interface) -> bool {
        self.0 & s.bit(interface) != 0
    }

    /// The names of the states of an instance for `interface` among them, for messages.
    pub fn list(self, interface: Interface) -> Vec<String> {
        ALL.iter()
            .filter(|s| self.contains(**s, interface) && interface.has(**s))
            .map(|s| s.to_string())
            .collect()
    }

    /// Whether none of them is a state of an instance for `interface`.
    fn none_for(self, interface: Interface) -> bool {
        self.0 & (0xFFFF << (HALF * interface as u32)) == 0
    }

    /// The same states, for instances of `interface` only.
    const fn only(self, interface: Interface) -> States {
        States(self.0 & (0xFFFF << (HALF * interface as u32)))
    }
}

/// `list` in instances of both interfaces.
const fn states(list: &[State]) -> States {
    let mut bits = 0;
    let mut i = 0;
    while i < list.len() {
        bits |= list[i].bit(Interface::CoSimulation) | list[i].bit(Interface::ModelExchange);
        i += 1;
    }
    States(bits)
}

use State::*;

impl States {
    const fn without(self, s: State) -> States {
        States(self.0 & !(s.bit(Interface::CoSimulation) | s.bit(Interface::ModelExchange)))
    }

    const fn with(self, s: State) -> States {
        States(self.0 | s.bit(Interface::CoSimulation) | s.bit(Interface::ModelExchange))
    }
}

/// Every state but Fatal.
const ALIVE: States = states(&ALL).without(Fatal);
/// States in which variable values can be read.
const READABLE: States = ALIVE.without(Instantiated);
const SETTABLE: States = states(&[Instantiated, InitializationMode, StepComplete, EventMode]);
const AFTER_STEP: States = states(&[StepComplete, StepFailed, StepCanceled, Terminated, Error]);
/// The two Model Exchange modes and the states after them (shared with Co-Simulation, whose
/// instances these functions refuse: [`ME`]).
const ME_AFTER_INIT: States = states(&[EventMode, ContinuousTimeMode, Terminated, Error]);
const CS: Interface = Interface::CoSimulation;
const ME: Interface = Interface::ModelExchange;

/// The FMI functions that act on an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Function {
    SetDebugLogging,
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
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    SetTime,
    SetContinuousStates,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
}

impl Function {
    pub fn name(self) -> &'static str {
        match self {
            Function::SetDebugLogging => "fmi2SetDebugLogging",
            Function::SetupExperiment => "fmi2SetupExperiment",
            Function::EnterInitializationMode => "fmi2EnterInitializationMode",
            Function::ExitInitializationMode => "fmi2ExitInitializationMode",
            Function::Terminate => "fmi2Terminate",
            Function::Reset => "fmi2Reset",
            Function::GetReal => "fmi2GetReal",
            Function::GetInteger => "fmi2GetInteger",
            Function::GetBoolean => "fmi2GetBoolean",
            Function::GetString => "fmi2GetString",
            Function::SetReal => "fmi2SetReal",
            Function::SetInteger => "fmi2SetInteger",
            Function::SetBoolean => "fmi2SetBoolean",
            Function::SetString => "fmi2SetString",
            Function::GetFmuState => "fmi2GetFMUstate",
            Function::SetFmuState => "fmi2SetFMUstate",
            Function::FreeFmuState => "fmi2FreeFMUstate",
            Function::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            Function::SerializeFmuState => "fmi2SerializeFMUstate",
            Function::DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            Function::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Function::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Function::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Function::DoStep => "fmi2DoStep",
            Function::CancelStep => "fmi2CancelStep",
            Function::GetStatus => "fmi2GetStatus",
            Function::GetRealStatus => "fmi2GetRealStatus",
            Function::GetIntegerStatus => "fmi2GetIntegerStatus",
            Function::GetBooleanStatus => "fmi2GetBooleanStatus",
            Function::GetStringStatus => "fmi2GetStringStatus",
            Function::SetTime => "fmi2SetTime",
            Function::SetContinuousStates => "fmi2SetContinuousStates",
            Function::EnterEventMode => "fmi2EnterEventMode",
            Function::NewDiscreteStates => "fmi2NewDiscreteStates",
            Function::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            Function::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            Function::GetDerivatives => "fmi2GetDerivatives",
            Function::GetEventIndicators => "fmi2GetEventIndicators",
            Function::GetContinuousStates => "fmi2GetContinuousStates",
            Function::GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
        }
    }

    /// The interface the function belongs to, if the table allows it in instances of one
    /// only: it is an illegal call on an instance of the other, in a state they share too.
    pub fn interface(self) -> Option<Interface> {
        let allowed = self.allowed_in();
        let (cs, me) = (Interface::CoSimulation, Interface::ModelExchange);
        match (allowed.none_for(cs), allowed.none_for(me)) {
            (true, false) => Some(me),
            (false, true) => Some(cs),
            _ => None,
        }
    }

    /// Whether the function may be called in `state` of an instance for `interface`.
    #[inline(always)]
    pub fn allowed(self, state: State, interface: Interface) -> bool {
        self.allowed_in().contains(state, interface)
    }

    /// The base type a getter or setter accesses.
    pub fn base_type(self) -> Option<BaseType> {
        match self {
            Function::GetReal | Function::SetReal => Some(BaseType::Real),
            Function::GetInteger | Function::SetInteger => Some(BaseType::Integer),
            Function::GetBoolean | Function::SetBoolean => Some(BaseType::Boolean),
            Function::GetString | Function::SetString => Some(BaseType::String),
            _ => None,
        }
    }

    /// The states in which the function may be called: the tables of FMI 2.0 sections 4.2.4
    /// and 3.2.3.
    pub fn allowed_in(self) -> States {
        match self {
            Function::SetDebugLogging | Function::Reset => ALIVE,
            Function::SetupExperiment | Function::EnterInitializationMode => {
                states(&[Instantiated])
            }
            Function::ExitInitializationMode => states(&[InitializationMode]),
            Function::Terminate => {
                states(&[StepComplete, StepFailed, EventMode, ContinuousTimeMode])
            }
            Function::GetReal
            | Function::GetInteger
            | Function::GetBoolean
            | Function::GetString
            | Function::GetDirectionalDerivative => READABLE,
            // In Continuous-Time Mode only continuous (Real) inputs change.
            Function::SetReal => SETTABLE.with(ContinuousTimeMode),
            Function::SetInteger | Function::SetBoolean | Function::SetString => SETTABLE,
            Function::SetRealInputDerivatives => SETTABLE.only(CS),
            Function::GetFmuState
            | Function::SetFmuState
            | Function::FreeFmuState
            | Function::SerializedFmuStateSize
            | Function::SerializeFmuState
            | Function::DeSerializeFmuState => ALIVE,
            Function::GetRealOutputDerivatives => AFTER_STEP.only(CS),
            Function::DoStep => states(&[StepComplete]).only(CS),
            // Steps are synchronous: there is never a step in progress to cancel.
            Function::CancelStep => states(&[]),
            Function::GetStatus
            | Function::GetRealStatus
            | Function::GetIntegerStatus
            | Function::GetBooleanStatus
            | Function::GetStringStatus => states(&[StepComplete, StepFailed, Terminated]).only(CS),
            Function::SetTime => states(&[EventMode, ContinuousTimeMode]).only(ME),
            Function::SetContinuousStates | Function::CompletedIntegratorStep => {
                states(&[ContinuousTimeMode]).only(ME)
            }
            Function::EnterEventMode => states(&[EventMode, ContinuousTimeMode]).only(ME),
            Function::NewDiscreteStates | Function::EnterContinuousTimeMode => {
                states(&[EventMode]).only(ME)
            }
            Function::GetDerivatives => ME_AFTER_INIT.only(ME),
            Function::GetEventIndicators | Function::GetContinuousStates => {
                ME_AFTER_INIT.with(InitializationMode).only(ME)
            }
            Function::GetNominalsOfContinuousStates => ME_AFTER_INIT.with(Instantiated).only(ME),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_matches_the_standard_for_the_main_sequence() {
        let allowed = |f: Function, s: State| f.allowed(s, CS);
        assert!(allowed(Function::SetupExperiment, Instantiated));
        assert!(!allowed(Function::SetupExperiment, InitializationMode));
        assert!(allowed(Function::DoStep, StepComplete));
        assert!(!allowed(Function::DoStep, InitializationMode));
        assert!(!allowed(Function::GetReal, Instantiated));
        assert!(allowed(Function::GetReal, Error));
        assert!(!allowed(Function::Reset, Fatal));
        assert!(!allowed(Function::CancelStep, StepComplete));
    }

    #[test]
    fn table_matches_the_standard_for_model_exchange() {
        let allowed = |f: Function, s: State| f.allowed(s, ME);
        assert!(allowed(Function::NewDiscreteStates, EventMode));
        assert!(!allowed(Function::NewDiscreteStates, ContinuousTimeMode));
        assert!(allowed(Function::SetContinuousStates, ContinuousTimeMode));
        assert!(!allowed(Function::SetContinuousStates, EventMode));
        assert!(
            allowed(Function::SetTime, EventMode) && allowed(Function::SetTime, ContinuousTimeMode)
        );
        assert!(allowed(Function::GetDerivatives, ContinuousTimeMode));
        assert!(!allowed(Function::GetDerivatives, Instantiated));
        assert!(!allowed(Function::GetDerivatives, InitializationMode));
        assert!(allowed(Function::GetEventIndicators, InitializationMode));
        assert!(allowed(
            Function::GetNominalsOfContinuousStates,
            Instantiated
        ));
        assert!(allowed(Function::GetContinuousStates, Terminated));
        assert!(allowed(Function::SetReal, ContinuousTimeMode));
        assert!(!allowed(Function::SetInteger, ContinuousTimeMode));
        assert!(allowed(Function::Terminate, ContinuousTimeMode));
        assert!(allowed(Function::GetReal, Terminated));
        // A function of one interface is refused by instances of the other, in the states
        // they share too.
        assert!(!allowed(Function::GetStatus, Terminated));
        assert!(!Function::GetContinuousStates.allowed(Terminated, CS));
        assert!(!Function::DoStep.allowed(StepComplete, ME));
        assert_eq!(Function::DoStep.interface(), Some(CS));
        assert_eq!(Function::SetTime.interface(), Some(ME));
        assert_eq!(Function::GetReal.interface(), None);
        assert!(Interface::ModelExchange.has(EventMode) && !Interface::CoSimulation.has(EventMode));
        assert!(!Interface::ModelExchange.has(StepComplete));
    }
}
