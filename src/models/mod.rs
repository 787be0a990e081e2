//! The clutch models and the choice between them by GUID at `fmi2Instantiate`.

pub mod cone;
pub mod dog;
pub mod friction_clutch;
#[cfg(any(test, feature = "panic-test"))]
pub mod panicky;
pub mod running;

/// The message of the panic that a `panic-test` build provokes (`panicky.rs`): found in a
/// library, it marks a test build, which the packer refuses.
pub const PANIC_TEST_MESSAGE: &str = "provoked for the test";
pub mod shared;

use crate::fmi::logger::Logger;
use crate::instance::{Component, Instance, Model};
use cone::Cone;
use dog::Dog;

/// A new instance of the model whose GUID is `guid`. One binary serves every model; the GUID
/// an importer passes comes from the modelDescription.xml beside it.
pub fn instantiate(guid: &str, log: Logger) -> Result<Box<dyn Component>, String> {
    let cone = &Cone::description().guid;
    let dog = &Dog::description().guid;
    if guid == cone {
        #[cfg(feature = "panic-test")]
        return Ok(Box::new(Instance::<panicky::Panicky>::new(log)));
        #[cfg(not(feature = "panic-test"))]
        return Ok(Box::new(Instance::<Cone>::new(log)));
    }
    if guid == dog {
        return Ok(Box::new(Instance::<Dog>::new(log)));
    }
    Err(format!(
        "fmuGUID = \"{guid}\" does not match the GUID of any model description of this binary \
         (Cone: \"{cone}\", Dog: \"{dog}\"); the binary and modelDescription.xml do not belong \
         together"
    ))
}
