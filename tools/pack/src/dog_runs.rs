//! The runs shown in Dog.fmu's documentation: the default run, a gear shift with the two-mode
//! model that waits for the speeds to match, an engagement of the friction clutch
//! approximation by a linkage ramp, the backlash model engaging (by `x_S` and by the conserving
//! port) and pulled out under load, and the modal model blocked until the speeds match.

use clutch_fmu::instance::Model;
use clutch_fmu::models::dog::{Dog, DogVariables};

use crate::plot::{self, Panel};
use crate::runs::{self, flag, series};
use clutch_fmu::variables::units::{RAD_PER_DEG, RPM_PER_RAD_S};

type Rows = runs::Rows<DogVariables>;

/// Enumeration values of docs/design/interface.md (item 1 first).
const FRICTION_CLUTCH_APPROXIMATION: i32 = 2;
const PHYSICAL_SIGNAL: i32 = 1;
const DYNAMIC_WITH_BACKLASH: i32 = 3;
const DYNAMIC_MODAL: i32 = 4;
const CONSERVING_PORT: i32 = 2;
const LOCKED: i32 = 2;

fn simulate(
    v: DogVariables,
    h: f64,
    t_end: f64,
    inputs: impl FnMut(f64, &mut DogVariables),
) -> Result<Rows, String> {
    runs::simulate::<Dog>(v, h, t_end, inputs)
}

/// Every documentation plot: (caption, SVG).
pub fn plots() -> Result<Vec<(&'static str, String)>, String> {
    Ok(vec![
        default_run()?,
        gear_shift()?,
        friction_engagement()?,
        backlash_engagement()?,
        backlash_port_engagement()?,
        backlash_pull_out()?,
        modal_engagement()?,
    ])
}

fn speeds(rows: &Rows) -> Panel {
    Panel {
        y_label: "speed [rpm]",
        series: vec![
            ("w_R", series(rows, |v| v.w_R * RPM_PER_RAD_S)),
            ("w_H", series(rows, |v| v.w_H * RPM_PER_RAD_S)),
        ],
    }
}

/// The default experiment (what `fmpy simulate Dog.fmu` shows).
fn default_run() -> Result<(&'static str, String), String> {
    let exp = Dog::description().info.default_experiment;
    let rows = simulate(
        DogVariables::default(),
        exp.step_size,
        exp.stop_time,
        |_, _| {},
    )?;
    let panels = [
        speeds(&rows),
        Panel {
            y_label: "dissipated E_loss [J]",
            series: vec![("E_loss", series(&rows, |v| v.E_loss))],
        },
        Panel {
            y_label: "engaged [0/1]",
            series: vec![("engaged", series(&rows, |v| flag(v.engaged)))],
        },
    ];
    Ok((
        "Default run (fmpy simulate Dog.fmu): two-mode model, shift command S = 1, ring at \
         1000 rpm and hub at 997 rpm, within the 5 rpm engagement threshold: the teeth engage \
         at once, the speeds merge conserving momentum (2.5e-4 J lost in the impact) and the \
         shafts turn together.",
        plot::panels("Dog.fmu default run: immediate engagement", &panels)?,
    ))
}

/// Two-mode: a shift command at 20 ms while the hub is still 100 rpm slow; it waits.
fn gear_shift() -> Result<(&'static str, String), String> {
    let v = DogVariables {
        w_H_start: 900.0 / RPM_PER_RAD_S,
        S: 0.0,
        tau_H: 2.0,
        ..DogVariables::default()
    };
    let rows = simulate(v, 1e-3, 0.1, |t, v| {
        v.S = if t >= 0.02 - 1e-9 { 1.0 } else { 0.0 };
    })?;
    let panels = [
        speeds(&rows),
        Panel {
            y_label: "|w| [rpm]",
            series: vec![
                ("|w|", series(&rows, |v| v.w.abs() * RPM_PER_RAD_S)),
                (
                    "w_threshold",
                    series(&rows, |v| v.w_threshold * RPM_PER_RAD_S),
                ),
            ],
        },
        Panel {
            y_label: "signal [0/1]",
            series: vec![
                ("command S", series(&rows, |v| v.S)),
                ("engaged", series(&rows, |v| flag(v.engaged))),
            ],
        },
    ];
    Ok((
        "Two-mode gear shift: a 2 N.m torque brings the hub (900 rpm) up to the ring (1000 rpm). \
         The shift command at 20 ms waits while the speed difference is above w_threshold \
         (5 rpm); the teeth engage at the located instant it falls below, and the shafts then \
         accelerate together.",
        plot::panels("Two-mode: the shift waits for the speeds to match", &panels)?,
    ))
}

/// Friction clutch approximation: the linkage position x_S ramps to full engagement in 0.1 s.
fn friction_engagement() -> Result<(&'static str, String), String> {
    let v = DogVariables {
        torque_transmission_model: FRICTION_CLUTCH_APPROXIMATION,
        shift_linkage_model: PHYSICAL_SIGNAL,
        J_R: 0.1,
        J_H: 0.1,
        w_H_start: 0.0,
        T_max_const: 200.0,
        ..DogVariables::default()
    };
    let full = v.ring_hub_backlash + v.tooth_height;
    let rows = simulate(v, 1e-3, 0.15, |t, v| v.x_S = full * (t / 0.1).min(1.0))?;
    let panels = [
        Panel {
            y_label: "linkage X [mm]",
            series: vec![("X = x_S", series(&rows, |v| v.X * 1e3))],
        },
        Panel {
            y_label: "torque [N.m]",
            series: vec![
                ("tau", series(&rows, |v| v.tau)),
                (
                    "f T_max",
                    series(&rows, |v| v.F_linkage * v.teeth_mean_radius),
                ),
            ],
        },
        speeds(&rows),
        Panel {
            y_label: "locked [0/1]",
            series: vec![("locked", series(&rows, |v| flag(v.locked)))],
        },
    ];
    Ok((
        "Friction clutch approximation with a prescribed linkage position: the torque limit \
         f T_max rises linearly once the tooth overlap passes overlap_length_threshold (at \
         X = 6 mm) up to full overlap (13 mm); the teeth slip under it until the speeds meet \
         and the shafts lock. T_max_const = 200 N.m, J_R = J_H = 0.1 kg.m2.",
        plot::panels(
            "Friction approximation: engagement by a linkage ramp",
            &panels,
        )?,
    ))
}

/// Dynamic with backlash: blocked on the tooth tips, aligned, then impacts under load.
fn backlash_engagement() -> Result<(&'static str, String), String> {
    let v = DogVariables {
        torque_transmission_model: DYNAMIC_WITH_BACKLASH,
        w_R_start: 100.0,
        w_H_start: 110.0,
        delta_phi_start: 20.0 * RAD_PER_DEG,
        tau_R: 5.0,
        tau_H: -3.0,
        ..DogVariables::default()
    };
    let rows = simulate(v, 1e-4, 0.15, |_, _| {})?;
    let panels = [
        Panel {
            y_label: "relative angle dphi [deg]",
            series: vec![("dphi", series(&rows, |v| v.dphi / RAD_PER_DEG))],
        },
        Panel {
            y_label: "relative speed w [rpm]",
            series: vec![("w", series(&rows, |v| v.w * RPM_PER_RAD_S))],
        },
        Panel {
            y_label: "torque on the hub [N.m]",
            series: vec![("tau", series(&rows, |v| v.tau))],
        },
        Panel {
            y_label: "mode [0-3]",
            series: vec![("mode", series(&rows, |v| f64::from(v.mode)))],
        },
    ];
    Ok((
        "Dynamic with backlash, linkage fully engaged from the start: the teeth ride on their \
         tips (mode 1) until the gap at 0 deg comes round, then cross the 10 deg of play (mode \
         2) and hit the negative flank (mode 3). tau_R = 5 N.m and tau_H = -3 N.m press the \
         hub onto that flank: it bounces, each impact losing energy in the damper, until it \
         rests there, carrying the torque that keeps both shafts accelerating together.",
        plot::panels("Backlash: alignment, impacts, contact", &panels)?,
    ))
}

/// Dynamic with backlash through the conserving port: held at the blocking stop until the
/// teeth align, then engaged.
fn backlash_port_engagement() -> Result<(&'static str, String), String> {
    let v = DogVariables {
        torque_transmission_model: DYNAMIC_WITH_BACKLASH,
        shift_linkage_model: CONSERVING_PORT,
        w_R_start: 100.0,
        w_H_start: 110.0,
        delta_phi_start: 20.0 * RAD_PER_DEG,
        tau_R: 5.0,
        tau_H: -3.0,
        F_S: 100.0,
        ..DogVariables::default()
    };
    let rows = simulate(v, 1e-4, 0.1, |_, _| {})?;
    let panels = [
        Panel {
            y_label: "linkage X [mm]",
            series: vec![("X", series(&rows, |v| v.X * 1e3))],
        },
        Panel {
            y_label: "relative angle dphi [deg]",
            series: vec![("dphi", series(&rows, |v| v.dphi / RAD_PER_DEG))],
        },
        Panel {
            y_label: "force on the linkage [N]",
            series: vec![("F_linkage", series(&rows, |v| v.F_linkage))],
        },
        Panel {
            y_label: "mode [0-3]",
            series: vec![("mode", series(&rows, |v| f64::from(v.mode)))],
        },
    ];
    Ok((
        "Dynamic with backlash, conserving port: F_S = 100 N pushes the linkage onto the teeth \
         at 3 mm while they are on their tips, and the blocking stop holds it there (mode 1, \
         F_linkage = F_S). The torques turn the relative motion back; when dphi reaches the \
         gap at 0 deg the stop drops, the linkage crosses the overlap threshold, the teeth \
         latch (mode 2) and hit the negative flank (mode 3), while the linkage goes on to the \
         end stop at 13 mm.",
        plot::panels("Backlash, conserving port: held until aligned", &panels)?,
    ))
}

/// Dynamic with backlash through the conserving port: pulled out with the same force, loaded
/// and unloaded.
fn backlash_pull_out() -> Result<(&'static str, String), String> {
    let run = |load: f64| {
        let v = DogVariables {
            torque_transmission_model: DYNAMIC_WITH_BACKLASH,
            shift_linkage_model: CONSERVING_PORT,
            initial_state: LOCKED,
            w_R_start: 50.0,
            w_H_start: 50.0,
            delta_phi_start: if load > 0.0 { 5.0 * RAD_PER_DEG } else { 0.0 },
            tau_H: load,
            ..DogVariables::default()
        };
        simulate(v, 1e-4, 0.04, |t, v| {
            v.F_S = if t < 0.01 - 1e-9 { 0.0 } else { -150.0 };
        })
    };
    let (loaded, free) = (run(200.0)?, run(0.0)?);
    let panels = [
        Panel {
            y_label: "linkage X [mm]",
            series: vec![
                ("X, loaded", series(&loaded, |v| v.X * 1e3)),
                ("X, no load", series(&free, |v| v.X * 1e3)),
            ],
        },
        Panel {
            y_label: "force on the linkage [N]",
            series: vec![
                ("F_linkage, loaded", series(&loaded, |v| v.F_linkage)),
                ("F_linkage, no load", series(&free, |v| v.F_linkage)),
            ],
        },
        Panel {
            y_label: "tooth torque [N.m]",
            series: vec![("tau, loaded", series(&loaded, |v| v.tau))],
        },
    ];
    Ok((
        "Dynamic with backlash, conserving port: engaged, the linkage pulled back with 150 N \
         from 10 ms. Without load it moves at 1.5 m/s and the teeth let go at the overlap \
         threshold (X = 6 mm) after 4.7 ms. With 200 N.m on the hub the teeth carry 100 N.m, \
         and their friction (0.05 x 100 N.m / 50 mm = 100 N) holds the linkage back: it moves \
         at 0.5 m/s and the teeth let go after 14 ms, dropping the torque to 0. The shafts then \
         turn apart, and the teeth, out of line with the gap, push the linkage out of the \
         overlap band onto the blocking stop (the spike in F_linkage) on its way to the back \
         stop. F_linkage counts the tooth friction against engagement, negative here, and the \
         stops' forces as magnitudes.",
        plot::panels("Backlash: pulling out under load", &panels)?,
    ))
}

/// Dynamic modal: the linkage pushed against the engagement block until the speeds match.
fn modal_engagement() -> Result<(&'static str, String), String> {
    let v = DogVariables {
        torque_transmission_model: DYNAMIC_MODAL,
        w_R_start: 100.0,
        w_H_start: 90.0,
        tau_H: 2.0,
        F_S: 100.0,
        ..DogVariables::default()
    };
    let rows = simulate(v, 1e-4, 0.08, |_, _| {})?;
    let panels = [
        Panel {
            y_label: "linkage X [mm]",
            series: vec![("X", series(&rows, |v| v.X * 1e3))],
        },
        speeds(&rows),
        Panel {
            y_label: "force on the linkage [N]",
            series: vec![("F_linkage", series(&rows, |v| v.F_linkage))],
        },
        Panel {
            y_label: "mode [0-3]",
            series: vec![("mode", series(&rows, |v| f64::from(v.mode)))],
        },
    ];
    Ok((
        "Dynamic modal: F_S = 100 N pushes the linkage; the tooth tips meet at 3 mm while the \
         hub is still 10 rad/s slow, so the engagement block stops it (mode 1) and holds it \
         (static contact, mode 2). The moment the speed difference falls below w_threshold the \
         linkage is released, crosses the overlap threshold and the teeth engage (mode 3); it \
         then travels on to the end stop at 13 mm.",
        plot::panels("Modal: blocked until the speeds match", &panels)?,
    ))
}
