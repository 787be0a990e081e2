//! FMU state (docs/design/numerics.md P1, docs/design/fmi.md "FMU state") at the level of the
//! generic instance, for every model configuration of both FMUs: a state taken at 0.3 s and
//! restored reproduces the run to 0.6 s bit for bit, in the same instance and, serialized, in a new
//! one; damaged and foreign serialized states are rejected with a message. `tests/api.rs` covers
//! the C functions (handles, NULL arguments), `tests/python/test_fmu_state.py` a state carried from
//! one process to another.

#[path = "support/forged.rs"]
mod forged;

use clutch_fmu::instance::lifecycle::Function;
use clutch_fmu::instance::snapshot::{FORMAT_VERSION, MAGIC};
use clutch_fmu::instance::{Component, Instance, Model, StateBox};
use clutch_fmu::logging::Logger;
use clutch_fmu::models::cone::Cone;
use clutch_fmu::models::dog::Dog;
use clutch_fmu::variables::{BaseType, Value};

/// A configuration: integer and real start values, and an input change at 0.3 s (the instant
/// the state is taken), so that the restored runs go through new events.
struct Case<'a> {
    name: &'a str,
    ints: &'a [(&'a str, i32)],
    bools: &'a [(&'a str, bool)],
    reals: &'a [(&'a str, f64)],
    at_03: &'a [(&'a str, f64)],
}

const H: f64 = 1e-3;

fn new_instance<M: Model>() -> Instance<M> {
    let log = Logger::new(None, c"fmu-state".into(), false);
    Instance::<M>::new(log)
}

fn set_reals<M: Model>(instance: &mut Instance<M>, values: &[(&str, f64)]) {
    let vr = M::description().table.value_references();
    for &(name, value) in values {
        instance
            .set(Function::SetReal, &[vr[name]], &|_| Value::Real(value))
            .unwrap_or_else(|_| panic!("set {name}"));
    }
}

fn start<M: Model>(case: &Case) -> Instance<M> {
    let vr = M::description().table.value_references();
    let mut instance = new_instance::<M>();
    for &(name, value) in case.ints {
        instance
            .set(Function::SetInteger, &[vr[name]], &|_| {
                Value::Integer(value)
            })
            .unwrap_or_else(|_| panic!("{}: set {name}", case.name));
    }
    for &(name, value) in case.bools {
        instance
            .set(Function::SetBoolean, &[vr[name]], &|_| {
                Value::Boolean(value)
            })
            .unwrap_or_else(|_| panic!("{}: set {name}", case.name));
    }
    set_reals(&mut instance, case.reals);
    instance.setup_experiment(None, 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    instance
}

/// Every variable's value as bits, in value-reference order.
fn everything<M: Model>(instance: &mut Instance<M>) -> Vec<u64> {
    let table = &M::description().table;
    let mut out = Vec::new();
    for vr in 0..u32::try_from(table.len()).unwrap() {
        let function = match table.field(vr).unwrap().meta.kind.base_type() {
            BaseType::Real => Function::GetReal,
            BaseType::Integer => Function::GetInteger,
            BaseType::Boolean => Function::GetBoolean,
            BaseType::String => continue,
        };
        instance
            .get(function, &[vr], &mut |_, v| {
                out.push(match v {
                    Value::Real(x) => x.to_bits(),
                    Value::Integer(i) => u64::from(i.unsigned_abs()) ^ u64::from(i < 0),
                    Value::Boolean(b) => u64::from(b),
                })
            })
            .unwrap();
    }
    out
}

/// Steps from the instance's time to `t_end`, recording every variable after each step.
fn run_to<M: Model>(instance: &mut Instance<M>, t_end: f64) -> Vec<Vec<u64>> {
    let mut rows = Vec::new();
    let mut k = (instance.last_successful_time() / H).round();
    while (k + 0.5) * H < t_end {
        instance.enter(Function::DoStep).unwrap();
        assert!(instance.do_step(k * H, H).is_ok(), "step at {}", k * H);
        k += 1.0;
        rows.push(everything(instance));
    }
    rows
}

fn get_state<M: Model>(instance: &mut Instance<M>) -> StateBox {
    instance.enter(Function::GetFmuState).unwrap();
    instance.get_state(None).unwrap().expect("a new state")
}

fn p1<M: Model>(case: &Case) {
    let mut a = start::<M>(case);
    run_to(&mut a, 0.3);
    set_reals(&mut a, case.at_03);
    let state = get_state(&mut a);
    let first = run_to(&mut a, 0.6);
    assert_eq!(first.len(), 300, "{}", case.name);
    // The run changed something (the comparison below has something to compare).
    assert_ne!(first[0], first[299], "{}", case.name);
    // Restored in the same instance.
    a.set_state(&state).unwrap();
    assert_eq!(run_to(&mut a, 0.6), first, "{}: restored", case.name);
    // Serialized, into a new instance of the same model.
    let bytes = a
        .serialize_state(Function::SerializeFmuState, &state)
        .unwrap();
    let mut b = new_instance::<M>();
    let restored = b.deserialize_state(&bytes).unwrap();
    // The round trip is exact: the decoded state serializes to the same bytes.
    assert_eq!(
        b.serialize_state(Function::SerializeFmuState, &restored)
            .unwrap(),
        bytes,
        "{}",
        case.name
    );
    b.set_state(&restored).unwrap();
    assert_eq!(run_to(&mut b, 0.6), first, "{}: deserialized", case.name);
}

const CONE: &[Case<'static>] = &[
    Case {
        name: "Fixed, unlocked by a torque",
        ints: &[],
        bools: &[],
        reals: &[],
        at_03: &[("tau_B", 2000.0)],
    },
    Case {
        name: "VelocityDependent, Smooth",
        ints: &[("friction_model", 2), ("interpolation_method", 2)],
        bools: &[],
        reals: &[("mu_static", 0.45), ("thermal_mass", 5.0)],
        at_03: &[("tau_B", 2000.0)],
    },
    Case {
        name: "TemperatureDependent, conserving port",
        ints: &[("friction_model", 3), ("shift_linkage_model", 2)],
        bools: &[],
        reals: &[("mu_static", 0.45), ("F_S", 200.0), ("thermal_mass", 5.0)],
        at_03: &[("F_S", -200.0)],
    },
    Case {
        name: "TemperatureVelocityDependent, Smooth",
        ints: &[("friction_model", 4), ("interpolation_method", 2)],
        bools: &[],
        reals: &[("mu_static", 0.45), ("thermal_mass", 5.0)],
        at_03: &[("tau_B", 2000.0)],
    },
];

const DOG: &[Case<'static>] = &[
    Case {
        name: "two-mode, logic",
        ints: &[],
        bools: &[],
        reals: &[("w_H_start", 90.0), ("tau_H", 2.0)],
        at_03: &[("S", 0.0), ("tau_H", 50.0)],
    },
    Case {
        name: "two-mode, physical signal",
        ints: &[("two_mode_shift_linkage_model", 2)],
        bools: &[],
        reals: &[("w_H_start", 90.0), ("tau_H", 2.0), ("x_S", 0.013)],
        at_03: &[("x_S", 0.0), ("tau_H", 50.0)],
    },
    Case {
        name: "friction approximation, x_S, thermal",
        ints: &[("torque_transmission_model", 2)],
        bools: &[("has_thermal_port", true)],
        reals: &[
            ("J_R", 1.0),
            ("J_H", 1.0),
            ("w_H_start", 0.0),
            ("x_S", 0.0095),
        ],
        at_03: &[("tau_H", 800.0), ("Q_T", 1e6)],
    },
    Case {
        name: "friction approximation, conserving port",
        ints: &[("torque_transmission_model", 2), ("shift_linkage_model", 2)],
        bools: &[],
        reals: &[
            ("J_R", 1.0),
            ("J_H", 1.0),
            ("w_H_start", 0.0),
            ("F_S", 100.0),
        ],
        at_03: &[("F_S", -100.0)],
    },
    Case {
        name: "backlash, x_S",
        ints: &[("torque_transmission_model", 3)],
        bools: &[],
        reals: &[
            ("w_R_start", 100.0),
            ("w_H_start", 110.0),
            ("delta_phi_start", 0.35),
            ("tau_R", 5.0),
            ("tau_H", -3.0),
        ],
        at_03: &[("tau_H", 30.0)],
    },
    Case {
        name: "backlash, conserving port",
        ints: &[("torque_transmission_model", 3), ("shift_linkage_model", 2)],
        bools: &[],
        reals: &[
            ("w_R_start", 100.0),
            ("w_H_start", 110.0),
            ("delta_phi_start", 0.35),
            ("tau_R", 5.0),
            ("tau_H", -3.0),
            ("F_S", 100.0),
        ],
        at_03: &[("tau_H", 30.0), ("F_S", -150.0)],
    },
    Case {
        name: "modal",
        ints: &[("torque_transmission_model", 4)],
        bools: &[],
        reals: &[("w_H_start", 90.0), ("tau_H", 2.0), ("F_S", 100.0)],
        at_03: &[("F_S", -100.0)],
    },
];

#[test]
fn p1_every_cone_configuration() {
    for case in CONE {
        p1::<Cone>(case);
    }
    // And the whole cross product of friction model, interpolation and linkage, each pushed
    // into engagement and released at 0.3 s.
    let mut ints = Vec::new();
    for model in 1..=4 {
        for interpolation in 1..=2 {
            for linkage in 1..=2 {
                ints.push([
                    ("friction_model", model),
                    ("interpolation_method", interpolation),
                    ("shift_linkage_model", linkage),
                ]);
            }
        }
    }
    for ints in &ints {
        let case = Case {
            name: "cross product",
            ints,
            bools: &[],
            reals: &[("mu_static", 0.45), ("F_S", 200.0), ("thermal_mass", 5.0)],
            at_03: &[("F_S", -200.0), ("N", 0.0), ("tau_B", 500.0)],
        };
        p1::<Cone>(&case);
    }
}

#[test]
fn p1_every_dog_configuration() {
    for case in DOG {
        p1::<Dog>(case);
    }
}

#[test]
fn a_state_restores_the_life_cycle_state_and_the_parameters() {
    // Taken before initialization, restored after: the instance is back in Instantiated with
    // the values it had, and can be initialized again.
    let mut instance = new_instance::<Cone>();
    set_reals(&mut instance, &[("mu_static", 0.5)]);
    let early = get_state(&mut instance);
    instance.setup_experiment(None, 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    run_to(&mut instance, 0.01);
    instance.set_state(&early).unwrap();
    assert_eq!(instance.last_successful_time(), 0.0);
    assert!(instance.enter(Function::DoStep).is_err(), "not initialized");
    assert!(instance.enter(Function::SetupExperiment).is_ok());
    let vr = Cone::description().table.value_references()["mu_static"];
    instance.enter(Function::GetReal).unwrap_err();
    instance.setup_experiment(None, 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    let mut mu = 0.0;
    instance
        .get(Function::GetReal, &[vr], &mut |_, v| {
            if let Value::Real(x) = v {
                mu = x;
            }
        })
        .unwrap();
    assert_eq!(mu, 0.5);
}

/// The state as a fresh instance gets it through the serialized form.
fn through_bytes<M: Model>(instance: &mut Instance<M>, state: &StateBox) -> Instance<M> {
    let bytes = instance
        .serialize_state(Function::SerializeFmuState, state)
        .unwrap();
    let mut other = new_instance::<M>();
    let restored = other.deserialize_state(&bytes).expect("restored");
    other.set_state(&restored).unwrap();
    other
}

#[test]
fn a_state_taken_after_a_retune_continues_bit_for_bit_through_its_bytes() {
    // A tunable parameter changed between steps: the model is rebuilt from the variables on
    // restore, so the retuned value must be the one it runs with (and the integrator's
    // memory the one the retune left).
    let mut instance = start::<Cone>(&CONE[0]);
    run_to(&mut instance, 0.05);
    set_reals(&mut instance, &[("mu_kinetic", 0.2), ("c_visc", 0.01)]);
    let state = get_state(&mut instance);
    let mut other = through_bytes(&mut instance, &state);
    assert_eq!(run_to(&mut other, 0.3), run_to(&mut instance, 0.3));
}

#[test]
fn terminated_and_error_states_restore_through_their_bytes() {
    // Terminated: the model is kept; its outputs read back as they were.
    let mut instance = start::<Cone>(&CONE[0]);
    run_to(&mut instance, 0.1);
    instance.terminate().unwrap();
    let state = get_state(&mut instance);
    let mut other = through_bytes(&mut instance, &state);
    assert_eq!(everything(&mut other), everything(&mut instance));
    assert!(other.enter(Function::DoStep).is_err(), "terminated");
    // Error (a failed initialization): no model, only fmi2Reset and the getters go on.
    let mut failed = new_instance::<Cone>();
    set_reals(&mut failed, &[("J_B", -1.0)]);
    failed.setup_experiment(None, 0.0, None).unwrap();
    failed.enter_initialization_mode().unwrap();
    assert!(failed.exit_initialization_mode().is_err());
    let state = get_state(&mut failed);
    let mut other = through_bytes(&mut failed, &state);
    assert!(other.enter(Function::DoStep).is_err(), "in the Error state");
    other.enter(Function::Reset).unwrap();
    other.reset().unwrap();
    let mut again = start::<Cone>(&CONE[0]);
    assert_eq!(everything(&mut other).len(), everything(&mut again).len());
}

/// A serialized Cone state at 0.3 s of the default run.
fn cone_bytes() -> (Instance<Cone>, Vec<u8>) {
    let mut instance = start::<Cone>(&CONE[0]);
    run_to(&mut instance, 0.3);
    let state = get_state(&mut instance);
    let bytes = instance
        .serialize_state(Function::SerializeFmuState, &state)
        .unwrap();
    (instance, bytes)
}

/// Recomputes the checksum after an edit, so that the check behind it is reached.
fn with_crc(mut bytes: Vec<u8>) -> Vec<u8> {
    forged::recompute_crc(&mut bytes);
    bytes
}

fn rejection(instance: &mut Instance<Cone>, bytes: &[u8]) -> String {
    // The message goes to the (absent) logger; the status says it failed, and the reason is
    // checked through the snapshot module's message.
    assert!(instance.deserialize_state(bytes).is_err());
    match clutch_fmu::instance::snapshot::deserialize::<Cone>(bytes, &Cone::description().guid) {
        Ok(_) => panic!("accepted"),
        Err(m) => m,
    }
}

#[test]
fn damaged_serialized_states_are_rejected_with_a_message() {
    let (mut instance, bytes) = cone_bytes();
    assert_eq!(&bytes[..8], &MAGIC);
    // Every single flipped bit is caught (the checksum covers everything before it, and a
    // flip in the checksum itself no longer matches).
    for i in (0..bytes.len()).step_by(7) {
        let mut bad = bytes.clone();
        bad[i] ^= 0x10;
        let m = rejection(&mut instance, &bad);
        assert!(
            m.contains("corrupt")
                || m.contains("magic")
                || m.contains("version")
                || m.contains("GUID")
                || m.contains("truncated")
                || m.contains("after its checksum"),
            "byte {i}: {m}"
        );
    }
    // Every truncation.
    for n in 0..bytes.len() {
        let m = rejection(&mut instance, &bytes[..n]);
        assert!(
            m.contains("truncated") || m.contains("corrupt"),
            "{n} bytes: {m}"
        );
    }
    assert!(rejection(&mut instance, &[]).contains("truncated: it ends in the magic number"));
    // Bytes appended.
    let mut long = bytes.clone();
    long.push(0);
    assert!(rejection(&mut instance, &long).contains("1 bytes after its checksum"));
    // Another format version, with a valid checksum.
    let mut other = bytes.clone();
    other[8..12].copy_from_slice(&(FORMAT_VERSION + 1).to_le_bytes());
    let m = rejection(&mut instance, &with_crc(other));
    assert_eq!(
        m,
        format!(
            "it has format version {}; this FMU reads version {FORMAT_VERSION}",
            FORMAT_VERSION + 1
        )
    );
    // Not a state at all.
    let m = rejection(
        &mut instance,
        b"<?xml version=\"1.0\"?><fmiModelDescription/>",
    );
    assert_eq!(
        m,
        "it is not an FMU state of this library (wrong magic number)"
    );
    // A valid checksum over a payload that does not decode.
    let mut garbled = bytes.clone();
    let payload_start = forged::payload("Cone", &bytes).start;
    for b in &mut garbled[payload_start..payload_start + 16] {
        *b = 0xff;
    }
    let m = rejection(&mut instance, &with_crc(garbled));
    assert!(
        m.contains("payload does not decode") || m.contains("parameters are invalid"),
        "{m}"
    );
    // The instance is unharmed by all this and goes on.
    run_to(&mut instance, 0.31);
}

#[test]
fn a_state_of_the_other_model_is_rejected() {
    let (mut cone, bytes) = cone_bytes();
    let mut dog = start::<Dog>(&DOG[0]);
    // Serialized: the GUID says whose it is.
    assert!(dog.deserialize_state(&bytes).is_err());
    let Err(m) =
        clutch_fmu::instance::snapshot::deserialize::<Dog>(&bytes, &Dog::description().guid)
    else {
        panic!("accepted");
    };
    assert_eq!(
        m,
        format!(
            "it belongs to the model with GUID {}, not to this one ({})",
            Cone::description().guid,
            Dog::description().guid
        )
    );
    // In memory: the state's type says it.
    let state = get_state(&mut cone);
    assert!(dog.set_state(&state).is_err());
    assert!(
        dog.serialize_state(Function::SerializeFmuState, &state)
            .is_err()
    );
    let mut dog_state = get_state(&mut dog);
    assert!(
        cone.get_state(Some(&mut dog_state)).is_err(),
        "not overwritten"
    );
    // Both go on.
    run_to(&mut dog, 0.01);
    run_to(&mut cone, 0.31);
}

#[test]
fn a_state_passed_back_is_overwritten_in_place() {
    let mut instance = start::<Cone>(&CONE[0]);
    let mut state = get_state(&mut instance);
    let at_0 = instance
        .serialize_state(Function::SerializeFmuState, &state)
        .unwrap();
    let later = run_to(&mut instance, 0.2);
    assert!(instance.get_state(Some(&mut state)).unwrap().is_none());
    let at_02 = instance
        .serialize_state(Function::SerializeFmuState, &state)
        .unwrap();
    assert_ne!(at_0, at_02);
    let more = run_to(&mut instance, 0.3);
    instance.set_state(&state).unwrap();
    assert_eq!(run_to(&mut instance, 0.3), more);
    assert_eq!(later.len(), 200);
}

#[test]
fn a_forged_state_with_a_valid_checksum_is_rejected_when_inconsistent() {
    // A state taken before initialization (no model), its life-cycle state rewritten to
    // StepComplete (2), Terminated (5) or Fatal (7) with a valid checksum: restored, the
    // first would reach fmi2DoStep without a model (found by the fuzzer).
    let mut instance = new_instance::<Cone>();
    let state = get_state(&mut instance);
    let bytes = instance
        .serialize_state(Function::SerializeFmuState, &state)
        .unwrap();
    let payload_start = forged::payload("Cone", &bytes).start;
    assert_eq!(
        bytes[payload_start], 0,
        "Instantiated comes first in the payload"
    );
    for forged in [2, 5, 7] {
        let mut bad = bytes.clone();
        bad[payload_start] = forged;
        let bad = with_crc(bad);
        assert!(instance.deserialize_state(&bad).is_err(), "state {forged}");
    }
    // Unforged it is fine.
    assert!(instance.deserialize_state(&bytes).is_ok());
}

#[test]
fn a_forged_state_in_a_life_cycle_state_of_the_other_interface_is_rejected() {
    // A Co-Simulation state after steps (StepComplete, 2, with a model), its life-cycle state
    // rewritten to EventMode (8) or ContinuousTimeMode (9) with a valid checksum: a
    // Co-Simulation instance restored into a Model Exchange mode could never leave it
    // (fmi2DoStep is refused there).
    let (mut instance, bytes) = cone_bytes();
    let payload_start = forged::payload("Cone", &bytes).start;
    assert_eq!(
        bytes[payload_start], 2,
        "StepComplete comes first in the payload"
    );
    for forged in [8, 9] {
        let mut bad = bytes.clone();
        bad[payload_start] = forged;
        let m = rejection(&mut instance, &with_crc(bad));
        assert!(
            m.contains("does not match its content") && m.contains("for CoSimulation"),
            "{m}"
        );
    }
    assert!(instance.deserialize_state(&bytes).is_ok());
}

/// The reviewer's measurement (issue 14): real serialized states of the configurations of
/// `support/forged.rs`, each payload byte in turn set to 11, 12, 0x80 and 0xFF with the CRC-32
/// recomputed, then `fmi2DeSerializeFMUstate`, `fmi2SetFMUstate`, a few `fmi2DoStep` and every
/// output read through the exported functions. No call may return `fmi2Fatal` (before the
/// serialized form held the dynamic state only, 19 of 54872 did, panicking in the tables and
/// linkages of the forged parameters); a rejected state is logged by the function. Four of the
/// Dog's states make the test slow (a minute each in the debug profile): their inertia J_R or
/// J_H forged to about 1e-255, a valid parameter, makes the contact oscillate so fast that the
/// step fails only when its work is used up (`MAX_PIECES`).
#[test]
fn no_forged_state_reaches_fmi2_fatal() {
    use forged::{CONFIGS, Fmu, Outcome};
    log::set_logger(&ERRORS).expect("the only logger of this test process");
    log::set_max_level(log::LevelFilter::Error);
    let mut fatal = Vec::new();
    let mut total = 0;
    for config in CONFIGS {
        let original = forged::serialized(config);
        let (mut restored, mut rejected) = (0, 0);
        let mut fmu = Fmu::new(config.model, ERRORS.target);
        for at in forged::payload(config.model, &original) {
            for value in [11, 12, 0x80, 0xFF] {
                if original[at] == value {
                    continue;
                }
                let mut bytes = original.clone();
                bytes[at] = value;
                forged::recompute_crc(&mut bytes);
                total += 1;
                let logged = ERRORS.count();
                match forged::exercise(&fmu, &bytes) {
                    Outcome::Restored => restored += 1,
                    Outcome::Rejected => {
                        rejected += 1;
                        let last = ERRORS.last();
                        assert!(
                            ERRORS.count() > logged
                                && last.starts_with("fmi2DeSerializeFMUstate: "),
                            "{}: byte {at} = {value:#x} rejected without its message: {last:?}",
                            config.name
                        );
                    }
                    Outcome::Fatal(call) => {
                        fatal.push(format!("{}: byte {at} = {value:#x}: {call}", config.name));
                        fmu = Fmu::new(config.model, ERRORS.target);
                    }
                }
            }
        }
        println!("{}: {restored} restored, {rejected} rejected", config.name);
    }
    assert!(total > 0);
    assert!(
        fatal.is_empty(),
        "{} of {total} forged states reached fmi2Fatal:\n{}",
        fatal.len(),
        fatal.join("\n")
    );
}

/// The error messages logged under one instance name.
struct Errors {
    target: &'static str,
    messages: std::sync::Mutex<Vec<String>>,
}

impl Errors {
    fn count(&self) -> usize {
        self.messages.lock().unwrap().len()
    }

    fn last(&self) -> String {
        self.messages
            .lock()
            .unwrap()
            .last()
            .cloned()
            .unwrap_or_default()
    }
}

impl log::Log for Errors {
    fn enabled(&self, m: &log::Metadata) -> bool {
        m.target() == self.target
    }

    fn log(&self, r: &log::Record) {
        if r.target() == self.target && r.level() == log::Level::Error {
            let mut all = self.messages.lock().unwrap_or_else(|e| e.into_inner());
            all.push(r.args().to_string());
        }
    }

    fn flush(&self) {}
}

static ERRORS: Errors = Errors {
    target: "forged",
    messages: std::sync::Mutex::new(Vec::new()),
};
