//! The runs shown in Cone.fmu's documentation, one per kind of configuration, simulated with
//! the model itself as the FMU runs it (inputs held over each communication step).

use clutch_fmu::instance::Model;
use clutch_fmu::models::cone::{Cone, ConeVariables};

use crate::plot::{self, Panel};
use crate::runs::{self, flag, series};
use clutch_fmu::variables::units::RPM_PER_RAD_S;

/// Simulates `v` as [`runs::simulate`] does with Cone.
fn simulate(
    v: ConeVariables,
    h: f64,
    t_end: f64,
    inputs: impl FnMut(f64, &mut ConeVariables),
) -> Result<Rows, String> {
    runs::simulate::<Cone>(v, h, t_end, inputs)
}

/// Enumeration values of docs/design/interface.md (item 1 first).
const VELOCITY_DEPENDENT: i32 = 2;
const TEMPERATURE_DEPENDENT: i32 = 3;
const SMOOTH: i32 = 2;
const NEAREST: i32 = 2;
const CONSERVING_PORT: i32 = 2;
const LOCKED: i32 = 2;

type Rows = runs::Rows<ConeVariables>;

/// Every documentation plot: (caption, SVG).
pub fn plots() -> Result<Vec<(&'static str, String)>, String> {
    Ok(vec![
        default_run()?,
        velocity_table_run()?,
        heating_run()?,
        linkage_run()?,
    ])
}

/// The default experiment (what `fmpy simulate Cone.fmu` shows).
fn default_run() -> Result<(&'static str, String), String> {
    let exp = Cone::description().info.default_experiment;
    let rows = simulate(
        ConeVariables::default(),
        exp.step_size,
        exp.stop_time,
        |_, _| {},
    )?;
    let panels = [
        Panel {
            y_label: "speed [rpm]",
            series: vec![
                ("w_B", series(&rows, |v| v.w_B * RPM_PER_RAD_S)),
                ("w_F", series(&rows, |v| v.w_F * RPM_PER_RAD_S)),
            ],
        },
        Panel {
            y_label: "slip w [rpm]",
            series: vec![("w", series(&rows, |v| v.w * RPM_PER_RAD_S))],
        },
        Panel {
            y_label: "torque [N.m]",
            series: vec![
                ("tau", series(&rows, |v| v.tau)),
                ("tau_K", series(&rows, |v| v.tau_K)),
            ],
        },
        Panel {
            y_label: "dissipated E_loss [J]",
            series: vec![("E_loss", series(&rows, |v| v.E_loss))],
        },
        Panel {
            y_label: "locked [0/1]",
            series: vec![("locked", series(&rows, |v| flag(v.locked)))],
        },
    ];
    Ok((
        "Default run (fmpy simulate Cone.fmu): the slip falls linearly under kinetic friction \
         until the shafts lock.",
        plot::panels("Cone.fmu default run: slip, then lock", &panels)?,
    ))
}

/// VelocityDependent with the default table (0.3, 0.22, 0.19 at 0, 100, 1000 rad/s), Linear
/// and Smooth interpolation side by side.
fn velocity_table_run() -> Result<(&'static str, String), String> {
    let run = |interpolation: i32| {
        let v = ConeVariables {
            friction_model: VELOCITY_DEPENDENT,
            interpolation_method: interpolation,
            w_B_start: 2500.0 / RPM_PER_RAD_S,
            ..ConeVariables::default()
        };
        simulate(v, 1e-3, 0.4, |_, _| {})
    };
    let (linear, smooth) = (run(1)?, run(SMOOTH)?);
    // mu_S is the constant mu_static here, so mu_K = mu_static tau_K / tau_S exactly.
    let mu = |v: &ConeVariables| v.mu_static * v.tau_K / v.tau_S;
    let panels = [
        Panel {
            y_label: "slip |w| [rpm]",
            series: vec![
                ("Linear", series(&linear, |v| v.w.abs() * RPM_PER_RAD_S)),
                ("Smooth", series(&smooth, |v| v.w.abs() * RPM_PER_RAD_S)),
            ],
        },
        Panel {
            y_label: "kinetic coefficient mu_K [1]",
            series: vec![
                ("Linear", series(&linear, mu)),
                ("Smooth", series(&smooth, mu)),
            ],
        },
        Panel {
            y_label: "torque tau [N.m]",
            series: vec![
                ("Linear", series(&linear, |v| v.tau)),
                ("Smooth", series(&smooth, |v| v.tau)),
            ],
        },
    ];
    Ok((
        "VelocityDependent friction with the default table (mu_K 0.3, 0.22, 0.19 at |w| = 0, \
         100, 1000 rad/s, which are 0, 955 and 9549 rpm; drive side at 2500 rpm). Linear \
         interpolation has a kink at the 100 rad/s (955 rpm) breakpoint, located as an event; Smooth (makima) is continuously \
         differentiable, and on this coarse table it dips below 0.19 inside the long \
         100-1000 rad/s interval. mu_K rises as the slip falls, so the slip falls faster \
         towards the end.",
        plot::panels("Friction table: mu_K over |w|, Linear and Smooth", &panels)?,
    ))
}

/// docs/design/numerics.md F3: a locked clutch heated through port H loses grip at 390 K.
fn heating_run() -> Result<(&'static str, String), String> {
    let mut v = ConeVariables {
        friction_model: TEMPERATURE_DEPENDENT,
        n_T: 2,
        extrapolation_method: NEAREST,
        thermal_mass: 10.0,
        initial_state: LOCKED,
        J_B: 0.05,
        J_F: 0.2,
        w_B_start: 0.0,
        w_F_start: 0.0,
        tau_B: 40.0,
        N: 100.0,
        Q_H: 1500.0,
        alpha: std::f64::consts::FRAC_PI_2,
        d_i: 0.0,
        d_o: 3.0,
        ..ConeVariables::default()
    };
    v.temperature_vector[..2].copy_from_slice(&[300.0, 400.0]);
    v.mu_static_T_vector[..2].copy_from_slice(&[0.5, 0.3]);
    v.mu_kinetic_T_vector[..2].copy_from_slice(&[0.2, 0.2]);
    let rows = simulate(v, 1e-2, 1.0, |_, _| {})?;
    let panels = [
        Panel {
            y_label: "temperature T [degC]",
            series: vec![("T", series(&rows, |v| v.T - 273.15))],
        },
        Panel {
            y_label: "torque [N.m]",
            series: vec![
                ("tau_S", series(&rows, |v| v.tau_S)),
                ("tau", series(&rows, |v| v.tau)),
            ],
        },
        Panel {
            y_label: "speed [rpm]",
            series: vec![
                ("w_B", series(&rows, |v| v.w_B * RPM_PER_RAD_S)),
                ("w_F", series(&rows, |v| v.w_F * RPM_PER_RAD_S)),
            ],
        },
        Panel {
            y_label: "locked [0/1]",
            series: vec![("locked", series(&rows, |v| flag(v.locked)))],
        },
    ];
    Ok((
        "TemperatureDependent friction with the thermal port (docs/design/numerics.md F3): 1500 W flow into \
         a 10 J/K thermal mass; the static limit falls with temperature until, at 390 K \
         (t = 0.6 s, located inside a step of 0.01 s), it no longer holds the 32 N.m the \
         locked shafts need; the clutch slips and friction heats it further.",
        plot::panels("Heating: a locked clutch loses grip", &panels)?,
    ))
}

/// The conserving-port linkage pushed with 100 N, then pulled back at 0.3 s.
fn linkage_run() -> Result<(&'static str, String), String> {
    let v = ConeVariables {
        shift_linkage_model: CONSERVING_PORT,
        ..ConeVariables::default()
    };
    let rows = simulate(v, 1e-3, 0.4, |t, v| {
        v.F_S = if t < 0.3 - 1e-9 { 100.0 } else { -100.0 };
    })?;
    let panels = [
        Panel {
            y_label: "linkage X [mm]",
            series: vec![("X", series(&rows, |v| v.X * 1e3))],
        },
        Panel {
            y_label: "force [N]",
            series: vec![
                ("F_S", series(&rows, |v| v.F_S)),
                ("F_N", series(&rows, |v| v.F_N)),
            ],
        },
        Panel {
            y_label: "speed [rpm]",
            series: vec![
                ("w_B", series(&rows, |v| v.w_B * RPM_PER_RAD_S)),
                ("w_F", series(&rows, |v| v.w_F * RPM_PER_RAD_S)),
            ],
        },
        Panel {
            y_label: "locked [0/1]",
            series: vec![("locked", series(&rows, |v| flag(v.locked)))],
        },
    ];
    Ok((
        "Conserving-port shift linkage with the defaults: F_S = 100 N moves the linkage at \
         F_S / b = 1 m/s across the 3 mm clearance; the cone meets the cup at 3 ms and the \
         normal force rises to F_S as the ring stop settles; the shafts lock. At 0.3 s the \
         force reverses: the cone lets go, the clutch is disengaged (no longer locked), and \
         the linkage travels back to the hard stop, where it rests 0.1 mm into the stop.",
        plot::panels("Shift linkage: engagement by a force", &panels)?,
    ))
}
