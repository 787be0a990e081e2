//! The clutch models and the choice between them by GUID at `fmi2Instantiate`.

pub mod cone;
pub mod shared;

use crate::fmi::logger::Logger;
use crate::instance::{Component, Instance, Model};
use cone::Cone;

/// A new instance of the model whose GUID is `guid`. One binary serves every model; the GUID
/// an importer passes comes from the modelDescription.xml beside it.
pub fn instantiate(guid: &str, log: Logger) -> Result<Box<dyn Component>, String> {
    let cone = &Cone::description().guid;
    if guid == cone {
        return Ok(Box::new(Instance::<Cone>::new(log)));
    }
    Err(format!(
        "fmuGUID = \"{guid}\" does not match the GUID of this FMU's model description \
         (Cone: \"{cone}\"); the binary and modelDescription.xml do not belong together"
    ))
}
