//! clutch-fmu: FMI 2.0 co-simulation FMUs of the Cone Clutch and Dog Clutch blocks.

pub mod integrator;
pub mod variables;
