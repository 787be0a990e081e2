//! Every exported function has exactly the signature of the official FMI 2.0 header: each
//! is assigned to its `fmi2XxxTYPE` typedef, as bindgen generated it from `fmi2FunctionTypes.h`
//! (crate fmi-sys). A mismatch in any argument or return type does not compile. The runtime
//! tests check that this list is the header's complete list of functions, and that the shared
//! library exports exactly these symbols and nothing else.

use clutch_fmu::fmi::api;
use fmi_sys::fmi2::*;

const _: fmi2GetTypesPlatformTYPE = Some(api::fmi2GetTypesPlatform);
const _: fmi2GetVersionTYPE = Some(api::fmi2GetVersion);
const _: fmi2SetDebugLoggingTYPE = Some(api::fmi2SetDebugLogging);
const _: fmi2InstantiateTYPE = Some(api::fmi2Instantiate);
const _: fmi2FreeInstanceTYPE = Some(api::fmi2FreeInstance);
const _: fmi2SetupExperimentTYPE = Some(api::fmi2SetupExperiment);
const _: fmi2EnterInitializationModeTYPE = Some(api::fmi2EnterInitializationMode);
const _: fmi2ExitInitializationModeTYPE = Some(api::fmi2ExitInitializationMode);
const _: fmi2TerminateTYPE = Some(api::fmi2Terminate);
const _: fmi2ResetTYPE = Some(api::fmi2Reset);
const _: fmi2GetRealTYPE = Some(api::fmi2GetReal);
const _: fmi2GetIntegerTYPE = Some(api::fmi2GetInteger);
const _: fmi2GetBooleanTYPE = Some(api::fmi2GetBoolean);
const _: fmi2GetStringTYPE = Some(api::fmi2GetString);
const _: fmi2SetRealTYPE = Some(api::fmi2SetReal);
const _: fmi2SetIntegerTYPE = Some(api::fmi2SetInteger);
const _: fmi2SetBooleanTYPE = Some(api::fmi2SetBoolean);
const _: fmi2SetStringTYPE = Some(api::fmi2SetString);
const _: fmi2GetFMUstateTYPE = Some(api::fmi2GetFMUstate);
const _: fmi2SetFMUstateTYPE = Some(api::fmi2SetFMUstate);
const _: fmi2FreeFMUstateTYPE = Some(api::fmi2FreeFMUstate);
const _: fmi2SerializedFMUstateSizeTYPE = Some(api::fmi2SerializedFMUstateSize);
const _: fmi2SerializeFMUstateTYPE = Some(api::fmi2SerializeFMUstate);
const _: fmi2DeSerializeFMUstateTYPE = Some(api::fmi2DeSerializeFMUstate);
const _: fmi2GetDirectionalDerivativeTYPE = Some(api::fmi2GetDirectionalDerivative);
const _: fmi2EnterEventModeTYPE = Some(api::fmi2EnterEventMode);
const _: fmi2NewDiscreteStatesTYPE = Some(api::fmi2NewDiscreteStates);
const _: fmi2EnterContinuousTimeModeTYPE = Some(api::fmi2EnterContinuousTimeMode);
const _: fmi2CompletedIntegratorStepTYPE = Some(api::fmi2CompletedIntegratorStep);
const _: fmi2SetTimeTYPE = Some(api::fmi2SetTime);
const _: fmi2SetContinuousStatesTYPE = Some(api::fmi2SetContinuousStates);
const _: fmi2GetDerivativesTYPE = Some(api::fmi2GetDerivatives);
const _: fmi2GetEventIndicatorsTYPE = Some(api::fmi2GetEventIndicators);
const _: fmi2GetContinuousStatesTYPE = Some(api::fmi2GetContinuousStates);
const _: fmi2GetNominalsOfContinuousStatesTYPE = Some(api::fmi2GetNominalsOfContinuousStates);
const _: fmi2SetRealInputDerivativesTYPE = Some(api::fmi2SetRealInputDerivatives);
const _: fmi2GetRealOutputDerivativesTYPE = Some(api::fmi2GetRealOutputDerivatives);
const _: fmi2DoStepTYPE = Some(api::fmi2DoStep);
const _: fmi2CancelStepTYPE = Some(api::fmi2CancelStep);
const _: fmi2GetStatusTYPE = Some(api::fmi2GetStatus);
const _: fmi2GetRealStatusTYPE = Some(api::fmi2GetRealStatus);
const _: fmi2GetIntegerStatusTYPE = Some(api::fmi2GetIntegerStatus);
const _: fmi2GetBooleanStatusTYPE = Some(api::fmi2GetBooleanStatus);
const _: fmi2GetStringStatusTYPE = Some(api::fmi2GetStringStatus);

/// The functions checked above, in the order of `fmi2Functions.h`.
const CHECKED: [&str; 44] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// The function names `fmi2Functions.h` declares (`FMI2_Export fmi2XxxTYPE fmi2Xxx;`).
fn header_functions() -> Vec<String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = std::process::Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--offline"])
        .args(["--filter-platform", "x86_64-unknown-linux-gnu"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    let text = String::from_utf8(out.stdout).expect("UTF-8");
    let manifest = text
        .split("\"manifest_path\":\"")
        .skip(1)
        .map(|s| s.split('"').next().unwrap())
        .find(|p| p.contains("/fmi-sys-"))
        .expect("fmi-sys is a dependency");
    let dir = std::path::Path::new(manifest).parent().unwrap();
    let header = std::fs::read_to_string(dir.join("fmi-standard2/headers/fmi2Functions.h"))
        .expect("the official header ships with fmi-sys");
    header
        .lines()
        .filter_map(|l| {
            let l = l.trim();
            let rest = l.strip_prefix("FMI2_Export ")?;
            let (ty, name) = rest.trim_end_matches(';').split_once(' ')?;
            (ty.ends_with("TYPE") && ty == format!("{}TYPE", name.trim()))
                .then(|| name.trim().to_owned())
        })
        .collect()
}

#[test]
fn every_function_of_the_header_is_exported_with_its_typedef() {
    let declared = header_functions();
    assert_eq!(
        declared.len(),
        44,
        "fmi2Functions.h declares 44 functions: {declared:?}"
    );
    assert_eq!(
        declared, CHECKED,
        "the list checked at compile time is the header's"
    );
}

#[test]
fn the_library_exports_exactly_the_fmi2_functions() {
    // The cdylib cargo builds beside this test executable, in target/<profile>/deps.
    let exe = std::env::current_exe().expect("the test executable's path");
    let path = exe
        .parent()
        .expect("target/<profile>/deps")
        .join("libclutch_fmu.so");
    let out = std::process::Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(&path)
        .output()
        .expect("nm (binutils) runs");
    assert!(
        out.status.success(),
        "nm failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut exported: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|line| line.split_whitespace().last())
        .map(|name| name.split('@').next().unwrap_or(name).to_owned())
        .collect();
    exported.sort();
    let mut expected = header_functions();
    expected.sort();
    assert_eq!(exported, expected, "exported dynamic symbols of {path:?}");
}
