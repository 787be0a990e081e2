//! Forged FMU states, shared by the deterministic test (`tests/fmu_state.rs`, the reviewer's
//! measurement of issue 14) and the fuzz target `fuzz/fuzz_targets/forged_state.rs`: real
//! serialized states of several configurations of the Cone and the Dog, taken through the exported
//! functions called in process, payload bytes overwritten with the CRC-32 recomputed (so that
//! the content checks are reached), then restored and run a little. A call that returns
//! `fmi2Fatal` (a panic caught at the boundary) is a finding.

#![allow(dead_code)] // each user takes what it needs

use std::collections::HashMap;
use std::ffi::CString;
use std::ops::Range;
use std::ptr;
use std::sync::OnceLock;

use clutch_fmu::fmi::api;
use clutch_fmu::models::{MODELS, Registered};
use clutch_fmu::variables::{BaseType, Causality, value_references_of};
use fmi_sys::fmi2::logger::callback_logger_handler;
use fmi_sys::fmi2::*;

const OK: fmi2Status = fmi2Status_fmi2OK;
const WARNING: fmi2Status = fmi2Status_fmi2Warning;
const FATAL: fmi2Status = fmi2Status_fmi2Fatal;
/// Communication step size.
const H: f64 = 1e-3;
/// Steps made on a restored state.
const STEPS: usize = 3;

/// What the calls need of a model.
pub struct Info {
    identifier: &'static str,
    pub guid: String,
    vrs: HashMap<String, u32>,
    /// Outputs by base type: Real, Integer, Boolean.
    outputs: [Vec<u32>; 3],
}

impl Info {
    fn of(model: &dyn Registered) -> Info {
        let variables = model.variables();
        let outputs = |base| value_references_of(&variables, Causality::Output, base);
        Info {
            identifier: model.identifier(),
            guid: model.guid().to_owned(),
            vrs: variables
                .iter()
                .map(|s| (s.name.clone(), s.value_reference))
                .collect(),
            outputs: [
                outputs(BaseType::Real),
                outputs(BaseType::Integer),
                outputs(BaseType::Boolean),
            ],
        }
    }
}

/// The registered model with modelIdentifier `model`.
pub fn info(model: &str) -> &'static Info {
    static INFOS: OnceLock<Vec<Info>> = OnceLock::new();
    INFOS
        .get_or_init(|| MODELS.iter().map(|&m| Info::of(m)).collect())
        .iter()
        .find(|i| i.identifier == model)
        .unwrap_or_else(|| panic!("no registered model {model}"))
}

/// One co-simulation instance logging through fmi-sys's handler (to the `log` crate, under
/// the instance name), freed on drop.
pub struct Fmu {
    pub c: fmi2Component,
    /// The modelIdentifier.
    pub model: &'static str,
    _name: CString,
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl Fmu {
    pub fn new(model: &'static str, name: &str) -> Fmu {
        let name = CString::new(name).expect("a name without NUL");
        let guid = CString::new(info(model).guid.as_str()).expect("a GUID without NUL");
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(callback_logger_handler),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: ptr::null_mut(),
        });
        // SAFETY: valid strings and callbacks, kept alive in the returned value.
        let c = unsafe {
            api::fmi2Instantiate(
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                ptr::null(),
                &*callbacks,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate");
        Fmu {
            c,
            model,
            _name: name,
            _callbacks: callbacks,
        }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: a live instance, freed once.
        unsafe { api::fmi2FreeInstance(self.c) };
    }
}

/// A configuration: the model (its modelIdentifier), parameter and input values by name, and
/// the steps of 1 ms made before the state is taken.
pub struct Config {
    pub name: &'static str,
    pub model: &'static str,
    pub ints: &'static [(&'static str, i32)],
    pub bools: &'static [(&'static str, bool)],
    pub reals: &'static [(&'static str, f64)],
    pub steps: usize,
}

/// The reviewer's configurations: the Cone with fixed friction, with the 2-D table and with
/// the conserving port, and each of the Dog's torque transmission models.
pub const CONFIGS: &[Config] = &[
    Config {
        name: "Cone, fixed friction",
        model: "Cone",
        ints: &[],
        bools: &[],
        reals: &[("tau_B", 20.0)],
        steps: 50,
    },
    Config {
        name: "Cone, TemperatureVelocityDependent (2-D table)",
        model: "Cone",
        ints: &[("friction_model", 4)],
        bools: &[],
        reals: &[("mu_static", 0.45), ("thermal_mass", 5.0)],
        steps: 50,
    },
    Config {
        name: "Cone, conserving port",
        model: "Cone",
        ints: &[("shift_linkage_model", 2)],
        bools: &[],
        reals: &[("F_S", 200.0)],
        steps: 50,
    },
    Config {
        name: "Dog, TwoMode",
        model: "Dog",
        ints: &[],
        bools: &[],
        reals: &[("w_H_start", 90.0), ("tau_H", 2.0)],
        steps: 50,
    },
    Config {
        name: "Dog, FrictionClutchApproximation, thermal, conserving port",
        model: "Dog",
        ints: &[("torque_transmission_model", 2), ("shift_linkage_model", 2)],
        bools: &[("has_thermal_port", true)],
        reals: &[
            ("J_R", 1.0),
            ("J_H", 1.0),
            ("w_H_start", 0.0),
            ("F_S", 100.0),
        ],
        steps: 50,
    },
    Config {
        name: "Dog, DynamicWithBacklash, conserving port",
        model: "Dog",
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
        steps: 50,
    },
    Config {
        name: "Dog, DynamicModal",
        model: "Dog",
        ints: &[("torque_transmission_model", 4)],
        bools: &[],
        reals: &[("w_H_start", 90.0), ("tau_H", 2.0), ("F_S", 100.0)],
        steps: 50,
    },
];

/// The serialized state of an instance of `config` after its steps.
pub fn serialized(config: &Config) -> Vec<u8> {
    let vr = &info(config.model).vrs;
    let fmu = Fmu::new(config.model, "forged-source");
    let name = config.name;
    // SAFETY: a live instance, arrays of the lengths passed.
    unsafe {
        for &(n, value) in config.ints {
            assert_eq!(api::fmi2SetInteger(fmu.c, &vr[n], 1, &value), OK, "{name}");
        }
        for &(n, value) in config.bools {
            let value = fmi2Boolean::from(value);
            assert_eq!(api::fmi2SetBoolean(fmu.c, &vr[n], 1, &value), OK, "{name}");
        }
        for &(n, value) in config.reals {
            assert_eq!(api::fmi2SetReal(fmu.c, &vr[n], 1, &value), OK, "{name}");
        }
        assert_eq!(api::fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(api::fmi2EnterInitializationMode(fmu.c), OK);
        assert_eq!(api::fmi2ExitInitializationMode(fmu.c), OK, "{name}");
        for k in 0..config.steps {
            let s = api::fmi2DoStep(fmu.c, k as f64 * H, H, 1);
            assert!(s == OK || s == WARNING, "{name}: step {k}");
        }
        let mut state: fmi2FMUstate = ptr::null_mut();
        assert_eq!(api::fmi2GetFMUstate(fmu.c, &mut state), OK);
        let mut size = 0;
        assert_eq!(api::fmi2SerializedFMUstateSize(fmu.c, state, &mut size), OK);
        let mut bytes = vec![0 as fmi2Byte; size];
        let s = api::fmi2SerializeFMUstate(fmu.c, state, bytes.as_mut_ptr(), size);
        assert_eq!(s, OK);
        assert_eq!(api::fmi2FreeFMUstate(fmu.c, &mut state), OK);
        bytes.into_iter().map(|b| b as u8).collect()
    }
}

/// Where the payload lies in a serialized state of `model` (the layout of
/// `clutch_fmu::instance::snapshot`: magic, format version, GUID length, GUID, payload length,
/// payload, CRC-32).
pub fn payload(model: &str, bytes: &[u8]) -> Range<usize> {
    8 + 4 + 2 + info(model).guid.len() + 8..bytes.len() - 4
}

/// Makes the CRC-32 at the end consistent with the bytes before it again.
pub fn recompute_crc(bytes: &mut [u8]) {
    let n = bytes.len() - 4;
    let crc = crc32fast::hash(&bytes[..n]);
    bytes[n..].copy_from_slice(&crc.to_le_bytes());
}

/// What became of a forged state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Deserialized and restored; the steps and reads returned something other than
    /// fmi2Fatal.
    Restored,
    /// `fmi2DeSerializeFMUstate` refused it.
    Rejected,
    /// This call returned fmi2Fatal: the instance is unusable.
    Fatal(&'static str),
}

/// Deserializes `bytes` in `fmu`, restores the state, makes a few steps from its time and
/// reads every output.
pub fn exercise(fmu: &Fmu, bytes: &[u8]) -> Outcome {
    match run(fmu, bytes) {
        Ok(true) => Outcome::Restored,
        Ok(false) => Outcome::Rejected,
        Err(call) => Outcome::Fatal(call),
    }
}

fn run(fmu: &Fmu, bytes: &[u8]) -> Result<bool, &'static str> {
    let check = |s: fmi2Status, call: &'static str| if s == FATAL { Err(call) } else { Ok(s) };
    let bytes: Vec<fmi2Byte> = bytes.iter().map(|&b| b as fmi2Byte).collect();
    let c = fmu.c;
    let [reals, ints, bools] = &info(fmu.model).outputs;
    let mut state: fmi2FMUstate = ptr::null_mut();
    // SAFETY: a live instance; buffers of the lengths passed; `state` is freed below.
    unsafe {
        let s = api::fmi2DeSerializeFMUstate(c, bytes.as_ptr(), bytes.len(), &mut state);
        if check(s, "fmi2DeSerializeFMUstate")? != OK {
            return Ok(false);
        }
        let restored = check(api::fmi2SetFMUstate(c, state), "fmi2SetFMUstate");
        check(api::fmi2FreeFMUstate(c, &mut state), "fmi2FreeFMUstate")?;
        restored?;
        let mut t = 0.0;
        let s = api::fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t);
        if check(s, "fmi2GetRealStatus")? == OK {
            for _ in 0..STEPS {
                let s = check(api::fmi2DoStep(c, t, H, 1), "fmi2DoStep")?;
                if s != OK && s != WARNING {
                    break;
                }
                t += H;
            }
        }
        let mut r = vec![0.0; reals.len()];
        let s = api::fmi2GetReal(c, reals.as_ptr(), reals.len(), r.as_mut_ptr());
        check(s, "fmi2GetReal")?;
        let mut i = vec![0; ints.len()];
        let s = api::fmi2GetInteger(c, ints.as_ptr(), ints.len(), i.as_mut_ptr());
        check(s, "fmi2GetInteger")?;
        let mut b = vec![0; bools.len()];
        let s = api::fmi2GetBoolean(c, bools.as_ptr(), bools.len(), b.as_mut_ptr());
        check(s, "fmi2GetBoolean")?;
    }
    Ok(true)
}
