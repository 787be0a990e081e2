//! Physics shared by the clutch models.

pub mod friction;
pub mod shafts;
