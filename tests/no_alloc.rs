//! The master loop does not allocate (docs/design/numerics.md): a counting global allocator
//! watches the instance's step path (input checks, mode decision, integration with events,
//! outputs) and, through the exported C functions of this crate, a co-simulation master's
//! loop: `fmi2SetReal` of every Real input, `fmi2DoStep`, `fmi2GetReal`, `fmi2GetInteger` and
//! `fmi2GetBoolean` of every output, for every model and configuration of its transmission.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::CString;
use std::ptr;

use clutch_fmu::fmi::api::*;
use clutch_fmu::instance::lifecycle::{Function, Interface};
use clutch_fmu::instance::{Component, Instance, Model};
use clutch_fmu::logging::Logger;
use clutch_fmu::models::cone::Cone;
use clutch_fmu::models::dog::Dog;
use clutch_fmu::models::{MODELS, Registered};
use clutch_fmu::variables::{BaseType, Causality, Value, value_references_of};
use fmi_sys::fmi2::logger::callback_logger_handler;
use fmi_sys::fmi2::*;

struct Counting;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; the counters are thread-local cells that do not
// allocate.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        // SAFETY: the caller's contract for `alloc`.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract for `dealloc`.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn allocations_in(f: impl FnOnce()) -> usize {
    COUNT.with(|c| c.set(0));
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    COUNT.with(Cell::get)
}

/// Initializes `instance` (start time 0) and counts the allocations of `steps` steps of 1 ms.
fn allocations_in_steps(instance: &mut dyn Component, steps: usize) -> usize {
    instance.setup_experiment(None, 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    let mut t = 0.0;
    allocations_in(|| {
        for _ in 0..steps {
            instance.enter(Function::DoStep).unwrap();
            instance.do_step(t, 1e-3).unwrap();
            t += 1e-3;
        }
    })
}

#[test]
fn every_registered_model_steps_without_allocating_in_its_default_configuration() {
    for m in MODELS {
        let log = Logger::new(None, c"no-alloc".into(), false);
        let mut instance = m.instantiate(Interface::CoSimulation, log);
        let n = allocations_in_steps(&mut *instance, 300);
        assert_eq!(n, 0, "{}: {n} allocations in 300 steps", m.identifier());
    }
}

#[test]
fn do_step_allocates_nothing_across_slip_lock_and_unlock() {
    // The counter sees allocations.
    assert_eq!(allocations_in(|| drop(std::hint::black_box(vec![1u8]))), 1);
    let log = Logger::new(None, c"no-alloc".into(), false);
    let mut instance = Instance::<Cone>::new(log);
    let vr = Cone::description().table.value_references();
    let tau_b = [vr["tau_B"]];
    instance.setup_experiment(None, 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    let mut t = 0.0;
    let h = 1e-3;
    let step = |instance: &mut Instance<Cone>, t: &mut f64| {
        instance.enter(Function::DoStep).unwrap();
        instance.do_step(*t, h).unwrap();
        *t += h;
    };
    // The default run locks at 0.164 s: the steps below include slip and the lock event.
    let n = allocations_in(|| {
        for _ in 0..300 {
            step(&mut instance, &mut t);
        }
    });
    assert_eq!(n, 0, "{n} allocations in 300 steps through the lock");
    // A torque large enough to unlock, set between steps (setting an input may allocate; the
    // steps that follow, with the unlock event, must not).
    instance
        .set(Function::SetReal, &tau_b, &|_| Value::Real(2000.0))
        .unwrap();
    let n = allocations_in(|| {
        for _ in 0..100 {
            step(&mut instance, &mut t);
        }
    });
    assert_eq!(n, 0, "{n} allocations in 100 steps through the unlock");
    let mut locked = true;
    instance
        .get(Function::GetBoolean, &[vr["locked"]], &mut |_, v| {
            locked = v == Value::Boolean(true)
        })
        .unwrap();
    assert!(!locked, "the torque unlocked the clutch");
}

#[test]
fn do_step_allocates_nothing_in_any_configuration() {
    // Every friction model with both interpolations, and the conserving-port linkage pushed
    // into contact: table region events, heating, linkage contact and the lock.
    let vr = Cone::description().table.value_references();
    for model in 1..=4 {
        for interpolation in 1..=2 {
            for linkage in 1..=2 {
                let log = Logger::new(None, c"no-alloc".into(), false);
                let mut instance = Instance::<Cone>::new(log);
                let ints = [
                    vr["friction_model"],
                    vr["interpolation_method"],
                    vr["shift_linkage_model"],
                ];
                let values = [model, interpolation, linkage];
                instance
                    .set(Function::SetInteger, &ints, &|i| Value::Integer(values[i]))
                    .unwrap();
                let reals = [vr["mu_static"], vr["F_S"], vr["thermal_mass"]];
                let values = [0.45, 200.0, 5.0];
                instance
                    .set(Function::SetReal, &reals, &|i| Value::Real(values[i]))
                    .unwrap();
                let n = allocations_in_steps(&mut instance, 400);
                assert_eq!(
                    n, 0,
                    "model {model}, interpolation {interpolation}, linkage {linkage}"
                );
                let mut locked = false;
                instance
                    .get(Function::GetBoolean, &[vr["locked"]], &mut |_, v| {
                        locked = v == Value::Boolean(true)
                    })
                    .unwrap();
                assert!(
                    locked,
                    "model {model}, interpolation {interpolation}, linkage {linkage}: locks within 0.4 s"
                );
            }
        }
    }
}

#[test]
fn dog_do_step_allocates_nothing() {
    // Two-mode waiting for the speeds and engaging; the friction approximation with the
    // conserving-port linkage and the thermal port: lever regions, stops, lock; the backlash
    // model through alignment and impacts, with either linkage.
    let vr = Dog::description().table.value_references();
    type Settings = (
        &'static [(&'static str, i32)],
        &'static [(&'static str, f64)],
    );
    let cases: [Settings; 5] = [
        (&[], &[("w_H_start", 90.0), ("tau_H", 2.0)]),
        (
            &[("torque_transmission_model", 2), ("shift_linkage_model", 2)],
            &[
                ("J_R", 1.0),
                ("J_H", 1.0),
                ("w_H_start", 0.0),
                ("F_S", 100.0),
            ],
        ),
        // Backlash: blocked, aligned, impacts, resting on a flank.
        (
            &[("torque_transmission_model", 3)],
            &[
                ("w_R_start", 100.0),
                ("w_H_start", 110.0),
                ("delta_phi_start", 0.35),
                ("tau_R", 5.0),
                ("tau_H", -3.0),
            ],
        ),
        // Backlash with the conserving port: held at the blocking stop, aligned, engaged, the
        // tooth friction on the linkage while the teeth carry the load.
        (
            &[("torque_transmission_model", 3), ("shift_linkage_model", 2)],
            &[
                ("w_R_start", 100.0),
                ("w_H_start", 110.0),
                ("delta_phi_start", 0.35),
                ("tau_R", 5.0),
                ("tau_H", -3.0),
                ("F_S", 100.0),
            ],
        ),
        // Modal: blocked, held, released, engaged.
        (
            &[("torque_transmission_model", 4)],
            &[("w_H_start", 90.0), ("tau_H", 2.0), ("F_S", 100.0)],
        ),
    ];
    for (ints, reals) in cases {
        let log = Logger::new(None, c"no-alloc".into(), false);
        let mut instance = Instance::<Dog>::new(log);
        for &(name, value) in ints {
            instance
                .set(Function::SetInteger, &[vr[name]], &|_| {
                    Value::Integer(value)
                })
                .unwrap();
        }
        for &(name, value) in reals {
            instance
                .set(Function::SetReal, &[vr[name]], &|_| Value::Real(value))
                .unwrap();
        }
        instance
            .set(Function::SetBoolean, &[vr["has_thermal_port"]], &|_| {
                Value::Boolean(true)
            })
            .unwrap();
        let n = allocations_in_steps(&mut instance, 300);
        assert_eq!(n, 0, "{ints:?}");
        let mut engaged = false;
        instance
            .get(Function::GetBoolean, &[vr["engaged"]], &mut |_, v| {
                engaged = v == Value::Boolean(true)
            })
            .unwrap();
        assert!(engaged, "{ints:?}: engaged within 0.3 s");
    }
}

/// A master's loop of `steps` steps through the exported functions, on a new instance of `m`
/// with the Integer parameters `ints` set before initialization: each step sets every Real
/// input to a value of its own (its start value and a triangle wave), steps, and gets every
/// output of each base type. Returns the allocations counted in the loop and, after it, in a
/// refused `fmi2GetReal` (an unknown value reference: its message is formatted).
fn master_loop(m: &dyn Registered, ints: &[(&str, i32)], steps: usize) -> (usize, usize) {
    let variables = m.variables();
    let vr = |name: &str| -> u32 {
        let v = variables.iter().find(|v| v.name == name);
        v.unwrap_or_else(|| panic!("{}: no variable {name}", m.identifier()))
            .value_reference
    };
    let of = |causality, base| value_references_of(&variables, causality, base);
    let inputs = of(Causality::Input, BaseType::Real);
    let starts: Vec<f64> = inputs
        .iter()
        .map(|&r| match variables[r as usize].start {
            Value::Real(x) => x,
            other => panic!("a Real input starts at {other:?}"),
        })
        .collect();
    let (reals, integers, booleans) = (
        of(Causality::Output, BaseType::Real),
        of(Causality::Output, BaseType::Integer),
        of(Causality::Output, BaseType::Boolean),
    );
    assert!(!inputs.is_empty() && !reals.is_empty() && !integers.is_empty());
    assert!(!booleans.is_empty(), "{}", m.identifier());
    let mut u = vec![0.0; inputs.len()];
    let mut r = vec![f64::NAN; reals.len()];
    let mut i = vec![-1; integers.len()];
    let mut b = vec![-1; booleans.len()];
    let cb = fmi2CallbackFunctions {
        logger: Some(callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    };
    let guid = CString::new(m.guid()).unwrap();
    let what = format!("{} {ints:?}", m.identifier());
    const OK: fmi2Status = fmi2Status_fmi2OK;
    let h = 1e-3;
    // SAFETY: valid strings, callbacks that outlive the instance, and arrays of the lengths
    // passed, for a live instance freed at the end.
    unsafe {
        let c = fmi2Instantiate(
            c"no-alloc".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(!c.is_null(), "{what}");
        for &(name, value) in ints {
            assert_eq!(fmi2SetInteger(c, &vr(name), 1, &value), OK, "{what}");
        }
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK, "{what}");
        let mut t = 0.0;
        let n = allocations_in(|| {
            for k in 0..steps {
                let wave = (k % 20) as f64 / 10.0 - 1.0;
                for (j, (x, start)) in u.iter_mut().zip(&starts).enumerate() {
                    *x = start + 0.01 * start.abs().max(1.0) * wave * (j + 1) as f64;
                }
                assert_eq!(
                    fmi2SetReal(c, inputs.as_ptr(), inputs.len(), u.as_ptr()),
                    OK
                );
                assert_eq!(fmi2DoStep(c, t, h, 1), OK, "{what}: the step at t = {t}");
                t += h;
                assert_eq!(
                    fmi2GetReal(c, reals.as_ptr(), reals.len(), r.as_mut_ptr()),
                    OK
                );
                let s = fmi2GetInteger(c, integers.as_ptr(), integers.len(), i.as_mut_ptr());
                assert_eq!(s, OK);
                let s = fmi2GetBoolean(c, booleans.as_ptr(), booleans.len(), b.as_mut_ptr());
                assert_eq!(s, OK);
            }
        });
        assert!(r.iter().all(|x| x.is_finite()), "{what}: {r:?}");
        assert!(b.iter().all(|&x| x == 0 || x == 1), "{what}: {b:?}");
        let past = u32::try_from(variables.len()).unwrap();
        let mut x = 0.0;
        let refused = allocations_in(|| {
            assert_eq!(fmi2GetReal(c, &past, 1, &mut x), fmi2Status_fmi2Error);
        });
        fmi2FreeInstance(c);
        (n, refused)
    }
}

#[test]
fn a_master_loop_through_the_c_api_allocates_nothing() {
    // Every registered model in its default configuration, the Dog with each torque
    // transmission model and the Cone with each friction model.
    type Case = (&'static dyn Registered, Vec<(&'static str, i32)>);
    let mut cases: Vec<Case> = MODELS.iter().map(|&m| (m, vec![])).collect();
    let cone = MODELS[0];
    let dog = clutch_fmu::models::find(Dog::description().info.identifier).unwrap();
    assert_eq!(cone.identifier(), Cone::description().info.identifier);
    for model in 1..=4 {
        cases.push((cone, vec![("friction_model", model)]));
        cases.push((dog, vec![("torque_transmission_model", model)]));
    }
    for (m, ints) in cases {
        let (n, refused) = master_loop(m, &ints, 300);
        assert_eq!(
            n,
            0,
            "{} {ints:?}: {n} allocations in 300 steps",
            m.identifier()
        );
        // The counter sees the allocations of an error path, so the zero above can fail.
        assert!(refused > 0, "{} {ints:?}", m.identifier());
    }
}
