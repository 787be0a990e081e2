//! The clutch's lumped thermal mass (docs/design/cone.md section 6): `C dT/dt = P_loss + Q_H`, with
//! the dissipated power `P_loss` heating it and `Q_H` the heat flow into it through port H.

/// A lumped heat capacity `C > 0` (J/K).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalMass {
    pub heat_capacity: f64,
}

impl ThermalMass {
    /// `dT/dt` for dissipated power `p_loss` and heat flow `q_h` into the mass.
    pub fn temperature_rate(&self, p_loss: f64, q_h: f64) -> f64 {
        (p_loss + q_h) / self.heat_capacity
    }
}
