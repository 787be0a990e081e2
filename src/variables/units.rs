//! Units, display units and quantity types (FMI 2.0 sections 2.2.2 and 2.2.3).
//!
//! Every value is in SI units; display units let tools show rpm, deg, mm, degC, kN and kJ.
//! A display value is `factor * value + offset`.

/// One rpm in rad/s: `1500.0 * RAD_S_PER_RPM` is 1500 rpm in SI units.
pub const RAD_S_PER_RPM: f64 = std::f64::consts::PI / 30.0;
/// One rad/s in rpm: the factor of the display unit rpm.
pub const RPM_PER_RAD_S: f64 = 30.0 / std::f64::consts::PI;
/// One degree in rad.
pub const RAD_PER_DEG: f64 = std::f64::consts::PI / 180.0;
/// One rad in degrees: the factor of the display unit deg.
pub const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

/// Exponents of the SI base units (and rad) of a unit, as `<BaseUnit>` writes them.
#[derive(Clone, Copy, Debug, Default)]
pub struct BaseUnit {
    pub kg: i8,
    pub m: i8,
    pub s: i8,
    pub k: i8,
    pub rad: i8,
}

#[derive(Debug)]
pub struct DisplayUnit {
    pub name: &'static str,
    pub factor: f64,
    pub offset: f64,
}

#[derive(Debug)]
pub struct Unit {
    pub name: &'static str,
    pub base: BaseUnit,
    pub display_units: &'static [DisplayUnit],
}

/// A Real type definition: quantity, unit and preferred display unit.
#[derive(Debug)]
pub struct Quantity {
    pub name: &'static str,
    pub unit: &'static Unit,
    pub display_unit: Option<&'static str>,
}

const fn base(kg: i8, m: i8, s: i8, k: i8, rad: i8) -> BaseUnit {
    BaseUnit { kg, m, s, k, rad }
}

const fn display(name: &'static str, factor: f64) -> DisplayUnit {
    DisplayUnit {
        name,
        factor,
        offset: 0.0,
    }
}

pub static NEWTON_METRE: Unit = Unit {
    name: "N.m",
    base: base(1, 2, -2, 0, 0),
    display_units: &[],
};
pub static RAD_PER_S: Unit = Unit {
    name: "rad/s",
    base: base(0, 0, -1, 0, 1),
    display_units: &[display("rpm", RPM_PER_RAD_S)],
};
pub static RAD: Unit = Unit {
    name: "rad",
    base: base(0, 0, 0, 0, 1),
    display_units: &[display("deg", DEG_PER_RAD)],
};
pub static NEWTON: Unit = Unit {
    name: "N",
    base: base(1, 1, -2, 0, 0),
    display_units: &[display("kN", 1e-3)],
};
pub static KG_M2: Unit = Unit {
    name: "kg.m2",
    base: base(1, 2, 0, 0, 0),
    display_units: &[],
};
pub static METRE: Unit = Unit {
    name: "m",
    base: base(0, 1, 0, 0, 0),
    display_units: &[display("mm", 1e3)],
};
pub static WATT: Unit = Unit {
    name: "W",
    base: base(1, 2, -3, 0, 0),
    display_units: &[display("kW", 1e-3)],
};
pub static JOULE: Unit = Unit {
    name: "J",
    base: base(1, 2, -2, 0, 0),
    display_units: &[display("kJ", 1e-3)],
};
pub static KELVIN: Unit = Unit {
    name: "K",
    base: base(0, 0, 0, 1, 0),
    display_units: &[DisplayUnit {
        name: "degC",
        factor: 1.0,
        offset: -273.15,
    }],
};
pub static N_M_S_PER_RAD: Unit = Unit {
    name: "N.m.s/rad",
    base: base(1, 2, -1, 0, -1),
    display_units: &[],
};
pub static N_PER_M: Unit = Unit {
    name: "N/m",
    base: base(1, 0, -2, 0, 0),
    display_units: &[],
};
pub static N_S_PER_M: Unit = Unit {
    name: "N.s/m",
    base: base(1, 0, -1, 0, 0),
    display_units: &[],
};
pub static N_M_PER_RAD: Unit = Unit {
    name: "N.m/rad",
    base: base(1, 2, -2, 0, -1),
    display_units: &[],
};
pub static M_PER_S: Unit = Unit {
    name: "m/s",
    base: base(0, 1, -1, 0, 0),
    display_units: &[],
};
pub static J_PER_K: Unit = Unit {
    name: "J/K",
    base: base(1, 2, -2, -1, 0),
    display_units: &[display("kJ/K", 1e-3)],
};
pub static RAD_PER_S2: Unit = Unit {
    name: "rad/s2",
    base: base(0, 0, -2, 0, 1),
    display_units: &[],
};
pub static K_PER_S: Unit = Unit {
    name: "K/s",
    base: base(0, 0, -1, 1, 0),
    display_units: &[],
};
pub static ONE: Unit = Unit {
    name: "1",
    base: base(0, 0, 0, 0, 0),
    display_units: &[],
};

const fn quantity(name: &'static str, unit: &'static Unit, du: Option<&'static str>) -> Quantity {
    Quantity {
        name,
        unit,
        display_unit: du,
    }
}

pub static TORQUE: Quantity = quantity("Torque", &NEWTON_METRE, None);
pub static ANGULAR_VELOCITY: Quantity = quantity("AngularVelocity", &RAD_PER_S, Some("rpm"));
pub static ANGULAR_ACCELERATION: Quantity = quantity("AngularAcceleration", &RAD_PER_S2, None);
pub static TEMPERATURE_RATE: Quantity = quantity("TemperatureRate", &K_PER_S, None);
pub static ANGLE: Quantity = quantity("Angle", &RAD, Some("deg"));
pub static FORCE: Quantity = quantity("Force", &NEWTON, None);
pub static INERTIA: Quantity = quantity("MomentOfInertia", &KG_M2, None);
pub static LENGTH: Quantity = quantity("Length", &METRE, Some("mm"));
pub static POWER: Quantity = quantity("Power", &WATT, None);
pub static ENERGY: Quantity = quantity("Energy", &JOULE, None);
pub static TEMPERATURE: Quantity = quantity("ThermodynamicTemperature", &KELVIN, Some("degC"));
pub static HEAT_FLOW_RATE: Quantity = quantity("HeatFlowRate", &WATT, None);
pub static ROTATIONAL_DAMPING: Quantity =
    quantity("RotationalDampingConstant", &N_M_S_PER_RAD, None);
pub static TRANSLATIONAL_STIFFNESS: Quantity =
    quantity("TranslationalSpringConstant", &N_PER_M, None);
pub static TRANSLATIONAL_DAMPING: Quantity =
    quantity("TranslationalDampingConstant", &N_S_PER_M, None);
pub static HEAT_CAPACITY: Quantity = quantity("HeatCapacity", &J_PER_K, None);
pub static COEFFICIENT: Quantity = quantity("FrictionCoefficient", &ONE, None);
pub static ROTATIONAL_STIFFNESS: Quantity =
    quantity("RotationalSpringConstant", &N_M_PER_RAD, None);
pub static VELOCITY: Quantity = quantity("Velocity", &M_PER_S, None);
pub static DIMENSIONLESS: Quantity = quantity("Dimensionless", &ONE, None);
