//! clutch-fmu: FMI 2.0 co-simulation FMUs of the Cone Clutch and Dog Clutch blocks of Engee
//! (clones of Simscape Driveline's blocks).
//!
//! Data flows one way: inputs -> mode decision -> integration -> outputs.
//!
//! | module | concern |
//! |---|---|
//! | [`fmi`] | the FMI 2.0 C boundary: exported functions, panic guard, logger |
//! | [`logging`] | FMI statuses, log categories, the instance's logger |
//! | [`instance`] | the generic instance and its life-cycle state machine |
//! | [`variables`] | the variable table: value references, start values, units |
//! | [`model_description`] | the `modelDescription.xml` generator and the GUID |
//! | [`integrator`] | Dormand-Prince 5(4), event location, the stepping loop |
//! | [`physics`] | shared physics: friction state machine, shafts |
//! | [`models`] | one module per clutch model |

// The crate's lints are in Cargo.toml's [workspace.lints], for every target of every member.

pub mod fmi;
pub mod instance;
pub mod integrator;
pub mod logging;
pub mod model_description;
pub mod models;
pub mod physics;
pub mod variables;
