//! What both clutch models share at the interface: the enumeration types of
//! `docs/design/interface.md` and the parameter checks whose messages name the parameter, its value
//! and the rule.

use crate::integrator::Hybrid;
use crate::integrator::dopri5::Dopri5;
use crate::physics::linkage::Trajectory;
use crate::physics::table::{Extrapolation, Interpolation};
use crate::variables::{EnumType, Num};

pub static SHIFT_LINKAGE_MODEL: EnumType = EnumType {
    name: "ShiftLinkageModel",
    description: "How the shift linkage applies the engagement",
    items: &[
        (
            "PhysicalSignal",
            "normal force (Cone) or linkage position (Dog) from an input",
        ),
        (
            "ConservingPort",
            "shift linkage driven by a force input, with its position as output",
        ),
    ],
};

pub static FRICTION_MODEL: EnumType = EnumType {
    name: "FrictionModel",
    description: "Parameterization of the friction coefficients",
    items: &[
        ("Fixed", "fixed kinetic and static coefficients"),
        (
            "VelocityDependent",
            "kinetic coefficient from a table over |slip|",
        ),
        (
            "TemperatureDependent",
            "coefficients from tables over temperature (thermal port)",
        ),
        (
            "TemperatureVelocityDependent",
            "kinetic coefficient from a table over temperature and |slip| (thermal port)",
        ),
    ],
};

pub static INTERPOLATION: EnumType = EnumType {
    name: "Interpolation",
    description: "Table interpolation method",
    items: &[
        ("Linear", "piecewise linear"),
        ("Smooth", "modified Akima (makima)"),
    ],
};

pub static EXTRAPOLATION: EnumType = EnumType {
    name: "Extrapolation",
    description: "Table extrapolation method",
    items: &[
        ("Linear", "continue with the end slope"),
        ("Nearest", "hold the end value"),
        ("Error", "fail the step outside the table"),
    ],
};

pub static INITIAL_STATE: EnumType = EnumType {
    name: "InitialState",
    description: "Clutch state at the start",
    items: &[
        ("Unlocked", "slipping or free"),
        ("Locked", "shafts locked together"),
    ],
};

pub static LINKAGE_TRAVEL_DIRECTION: EnumType = EnumType {
    name: "LinkageTravelDirection",
    description: "Which shift linkage displacement engages the clutch",
    items: &[
        ("Positive", "positive displacement engages"),
        ("Negative", "negative displacement engages"),
    ],
};

/// A table axis or column padded to the interface's capacity of 10 breakpoints.
pub const fn pad<const K: usize>(v: [f64; K]) -> [f64; 10] {
    let mut out = [0.0; 10];
    let mut i = 0;
    while i < K {
        out[i] = v[i];
        i += 1;
    }
    out
}

/// The Dormand-Prince integrator of the shaft state (`friction_clutch::SHAFT_STATE`) at
/// relative tolerance `rtol`, with absolute tolerances from nominal values: speeds on the
/// scale of the initial speeds `w_a`, `w_b`, energies on the scale of the initial kinetic
/// energy of the inertia `j_total` (at least 1 rad/s and 1 J), the temperature on its start
/// value `temp`. The angles, and the temperature where it is constant (not `thermal`), are
/// left out of the error norm.
pub fn shaft_solver(
    rtol: f64,
    (w_a, w_b): (f64, f64),
    j_total: f64,
    temp: f64,
    thermal: bool,
) -> Dopri5<6> {
    let w_nominal = w_a.abs().max(w_b.abs()).max(1.0);
    let e_nominal = (0.5 * j_total * w_nominal * w_nominal).max(1.0);
    let (w_tol, e_tol) = (rtol * w_nominal, rtol * e_nominal);
    Dopri5::new(
        rtol,
        [0.0, 0.0, w_tol, w_tol, e_tol, rtol * temp],
        [false, false, true, true, true, thermal],
    )
}

/// An enumeration parameter's value as its item index (0-based), or the error naming it.
fn item(name: &str, e: &EnumType, value: i32) -> Result<usize, String> {
    match e.item_name(value) {
        Some(_) => Ok(usize::try_from(value - 1).expect("item values start at 1")),
        None => Err(format!(
            "{name} ({value}) must be one of the {} values 1 to {}",
            e.name,
            e.items.len()
        )),
    }
}

/// An enumeration parameter's value as one of `variants`, the Rust enum's values in the order
/// of `e`'s items; the error names the parameter, the value and the rule.
pub fn parse<T: Copy, const K: usize>(
    name: &str,
    e: &EnumType,
    value: i32,
    variants: [T; K],
) -> Result<T, String> {
    // Checked at every parse (initialization only, so it costs nothing that matters): the
    // tests parse every enumeration, so a variant list that lost step with its items fails
    // there first.
    assert_eq!(
        K,
        e.items.len(),
        "{name}: one variant per item of {}",
        e.name
    );
    item(name, e, value).map(|i| variants[i])
}

/// `shift_linkage_model` ([`SHIFT_LINKAGE_MODEL`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShiftLinkageModel {
    PhysicalSignal,
    ConservingPort,
}

impl ShiftLinkageModel {
    pub fn parse(value: i32) -> Result<ShiftLinkageModel, String> {
        use ShiftLinkageModel::*;
        parse(
            "shift_linkage_model",
            &SHIFT_LINKAGE_MODEL,
            value,
            [PhysicalSignal, ConservingPort],
        )
    }
}

/// `friction_model` ([`FRICTION_MODEL`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrictionModel {
    Fixed,
    VelocityDependent,
    TemperatureDependent,
    TemperatureVelocityDependent,
}

impl FrictionModel {
    pub fn parse(value: i32) -> Result<FrictionModel, String> {
        use FrictionModel::*;
        let all = [
            Fixed,
            VelocityDependent,
            TemperatureDependent,
            TemperatureVelocityDependent,
        ];
        parse("friction_model", &FRICTION_MODEL, value, all)
    }

    /// The models over temperature, which have a thermal mass.
    pub fn thermal(self) -> bool {
        matches!(
            self,
            FrictionModel::TemperatureDependent | FrictionModel::TemperatureVelocityDependent
        )
    }
}

/// `initial_state` ([`INITIAL_STATE`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InitialState {
    Unlocked,
    Locked,
}

impl InitialState {
    pub fn parse(value: i32) -> Result<InitialState, String> {
        use InitialState::*;
        parse("initial_state", &INITIAL_STATE, value, [Unlocked, Locked])
    }
}

/// `linkage_travel_direction` ([`LINKAGE_TRAVEL_DIRECTION`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LinkageTravelDirection {
    Positive,
    Negative,
}

impl LinkageTravelDirection {
    pub fn parse(value: i32) -> Result<LinkageTravelDirection, String> {
        use LinkageTravelDirection::*;
        parse(
            "linkage_travel_direction",
            &LINKAGE_TRAVEL_DIRECTION,
            value,
            [Positive, Negative],
        )
    }

    /// `+1` or `-1`: the engaging coordinate is `x_e = sign x`.
    pub fn sign(self) -> f64 {
        match self {
            LinkageTravelDirection::Positive => 1.0,
            LinkageTravelDirection::Negative => -1.0,
        }
    }
}

/// `name (value) must be ...` checks of Real parameters.
pub fn finite(name: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{name} ({v}) must be a finite number", v = Num(v)))
    }
}

pub fn positive(name: &str, v: f64) -> Result<f64, String> {
    if finite(name, v)? > 0.0 {
        Ok(v)
    } else {
        Err(format!("{name} ({v}) must be greater than 0", v = Num(v)))
    }
}

pub fn non_negative(name: &str, v: f64) -> Result<f64, String> {
    if finite(name, v)? >= 0.0 {
        Ok(v)
    } else {
        Err(format!(
            "{name} ({v}) must be greater than or equal to 0",
            v = Num(v)
        ))
    }
}

/// `a > b` for two parameters.
pub fn greater(a_name: &str, a: f64, b_name: &str, b: f64) -> Result<(), String> {
    if a > b {
        Ok(())
    } else {
        Err(format!(
            "{a_name} ({a}) must be greater than {b_name} ({b})",
            a = Num(a),
            b = Num(b)
        ))
    }
}

/// `values[i] > 0` for the first `n` elements of a table parameter (1-based in the message).
pub fn each_positive(name: &str, values: &[f64]) -> Result<(), String> {
    for (i, &v) in values.iter().enumerate() {
        if v.is_nan() || v <= 0.0 {
            return Err(format!(
                "{name}[{}] ({v}) must be greater than 0",
                i + 1,
                v = Num(v)
            ));
        }
    }
    Ok(())
}

/// `a > b[i]` for a scalar parameter and each element of a table parameter.
pub fn greater_than_each(a_name: &str, a: f64, b_name: &str, b: &[f64]) -> Result<(), String> {
    for (i, &v) in b.iter().enumerate() {
        greater(a_name, a, &format!("{b_name}[{}]", i + 1), v)?;
    }
    Ok(())
}

/// `a[i] > b[i]` element by element for two table parameters of the same length.
pub fn each_greater(a_name: &str, a: &[f64], b_name: &str, b: &[f64]) -> Result<(), String> {
    for (i, (&x, &y)) in a.iter().zip(b).enumerate() {
        greater(
            &format!("{a_name}[{}]", i + 1),
            x,
            &format!("{b_name}[{}]", i + 1),
            y,
        )?;
    }
    Ok(())
}

/// The table interpolation of the `interpolation_method` parameter.
pub fn interpolation(value: i32) -> Result<Interpolation, String> {
    use Interpolation::*;
    parse(
        "interpolation_method",
        &INTERPOLATION,
        value,
        [Linear, Smooth],
    )
}

/// The table extrapolation of the `extrapolation_method` parameter.
pub fn extrapolation(value: i32) -> Result<Extrapolation, String> {
    use Extrapolation::*;
    parse(
        "extrapolation_method",
        &EXTRAPOLATION,
        value,
        [Linear, Nearest, Error],
    )
}

/// The speed at time `t` on a linkage trajectory started at time `path.0`.
pub fn linkage_speed(path: &(f64, Trajectory), t: f64) -> f64 {
    let (t0, trajectory) = path;
    trajectory.speed(t - t0)
}

/// A model's system whose inputs are held over each communication step, and whose shift
/// linkage (if it has one) follows an exact trajectory that starts anew where they change.
pub trait HeldInputs<const N: usize>: Hybrid<N> {
    type Inputs: PartialEq;
    /// The inputs the system holds.
    fn held(&mut self) -> &mut Self::Inputs;
    /// The linkage position along the engaging direction at `t` (0 without a linkage).
    fn x_e(&self, t: f64) -> f64 {
        let _ = t;
        0.0
    }
    /// Starts the linkage's exact trajectory anew at `(t, x_e)` with the present inputs and
    /// contact state (nothing without a linkage).
    fn restart_linkage(&mut self, t: f64, x_e: f64) {
        let _ = (t, x_e);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_parameter_value_and_rule() {
        assert_eq!(
            greater("mu_static", 0.2, "mu_kinetic", 0.3).unwrap_err(),
            "mu_static (0.2) must be greater than mu_kinetic (0.3)"
        );
        assert_eq!(
            positive("J_B", 0.0).unwrap_err(),
            "J_B (0) must be greater than 0"
        );
        assert_eq!(
            non_negative("c_visc", f64::NAN).unwrap_err(),
            "c_visc (NaN) must be a finite number"
        );
        assert_eq!(
            item("friction_model", &FRICTION_MODEL, 5).unwrap_err(),
            "friction_model (5) must be one of the FrictionModel values 1 to 4"
        );
        assert_eq!(item("initial_state", &INITIAL_STATE, 2), Ok(1));
    }

    #[test]
    fn every_enumeration_item_parses_to_its_variant() {
        let n = |e: &EnumType| i32::try_from(e.items.len()).unwrap();
        for value in 1..=n(&SHIFT_LINKAGE_MODEL) {
            ShiftLinkageModel::parse(value).unwrap();
        }
        for value in 1..=n(&FRICTION_MODEL) {
            FrictionModel::parse(value).unwrap();
        }
        for value in 1..=n(&INITIAL_STATE) {
            InitialState::parse(value).unwrap();
        }
        for value in 1..=n(&LINKAGE_TRAVEL_DIRECTION) {
            LinkageTravelDirection::parse(value).unwrap();
        }
        for value in 1..=n(&INTERPOLATION) {
            interpolation(value).unwrap();
        }
        for value in 1..=n(&EXTRAPOLATION) {
            extrapolation(value).unwrap();
        }
        assert_eq!(InitialState::parse(2), Ok(InitialState::Locked));
        assert_eq!(extrapolation(3), Ok(Extrapolation::Error));
        assert_eq!(
            FrictionModel::parse(0).unwrap_err(),
            "friction_model (0) must be one of the FrictionModel values 1 to 4"
        );
    }
}
