//! The clutch models, and their registry ([`MODELS`]): the one list that `fmi2Instantiate`,
//! the packer and the tests iterate. A new model is a module here and one entry in the list.

pub mod cone;
pub mod dog;
pub mod friction_clutch;
#[cfg(any(test, feature = "panic-test"))]
pub mod panicky;
pub mod running;
pub mod shared;

use std::marker::PhantomData;

use crate::instance::lifecycle::Interface;
use crate::instance::{Component, Instance, Model};
use crate::logging::Logger;
use crate::model_description::{DefaultExperiment, ExchangeInfo};
use crate::variables::ScalarVariable;
use dog::Dog;

/// The message of the panic that a `panic-test` build provokes (`panicky.rs`): found in a
/// library, it marks a test build, which the packer refuses.
pub const PANIC_TEST_MESSAGE: &str = "provoked for the test";

/// One model of this library, without its types: what the C boundary, the packer and the
/// tests need of it.
pub trait Registered: Sync {
    /// `modelIdentifier`: the FMU's name and its binary's file name.
    fn identifier(&self) -> &'static str;
    /// The GUID of its model description, which `fmi2Instantiate` is given.
    fn guid(&self) -> &'static str;
    /// Its `modelDescription.xml`.
    fn xml(&self) -> &'static str;
    /// Its description with an empty guid attribute, which the GUID is the hash of.
    fn unsigned_xml(&self) -> String;
    fn default_experiment(&self) -> DefaultExperiment;
    /// Its scalar variables, in value-reference order.
    fn variables(&self) -> Vec<ScalarVariable<'static>>;
    /// The name of the scalar variable `vr` (`None` if there is none).
    fn variable_name(&self, vr: u32) -> Option<String>;
    /// What its description states for Model Exchange, which it offers beside Co-Simulation.
    fn exchange(&self) -> ExchangeInfo;
    /// A new instance for `interface` (`fmi2Instantiate` after its checks).
    fn instantiate(&self, interface: Interface, log: Logger) -> Box<dyn Component>;

    // For the packer's documentation page.
    /// The `description` attribute of its model description: what the model is, in a sentence.
    fn description(&self) -> &'static str;
}

/// The registry entry of model `M`.
struct Entry<M>(PhantomData<fn() -> M>);

impl<M: Model> Registered for Entry<M> {
    fn identifier(&self) -> &'static str {
        M::description().info.identifier
    }
    fn guid(&self) -> &'static str {
        &M::description().guid
    }
    fn xml(&self) -> &'static str {
        &M::description().xml
    }
    fn unsigned_xml(&self) -> String {
        M::description().unsigned_xml()
    }
    fn default_experiment(&self) -> DefaultExperiment {
        M::description().info.default_experiment
    }
    fn variables(&self) -> Vec<ScalarVariable<'static>> {
        M::description().table.scalar_variables()
    }
    fn variable_name(&self, vr: u32) -> Option<String> {
        M::description().table.name(vr)
    }
    fn exchange(&self) -> ExchangeInfo {
        M::description().info.exchange
    }
    fn instantiate(&self, interface: Interface, log: Logger) -> Box<dyn Component> {
        Box::new(Instance::<M>::for_interface(log, interface))
    }

    fn description(&self) -> &'static str {
        M::description().info.description
    }
}

/// The Cone's instances: in a `panic-test` build, a Cone that panics on demand.
#[cfg(not(feature = "panic-test"))]
type ConeInstances = cone::Cone;
#[cfg(feature = "panic-test")]
type ConeInstances = panicky::Panicky;

/// Every model of this library, in the order the packer and the tests list them.
pub static MODELS: [&dyn Registered; 2] = [
    &Entry::<ConeInstances>(PhantomData),
    &Entry::<Dog>(PhantomData),
];

/// The registered model with modelIdentifier `identifier`.
pub fn find(identifier: &str) -> Option<&'static dyn Registered> {
    MODELS
        .iter()
        .copied()
        .find(|m| m.identifier() == identifier)
}

/// A new instance of the model whose GUID is `guid`, for `interface`. One binary serves every
/// model; the GUID an importer passes comes from the modelDescription.xml beside it.
pub fn instantiate(
    guid: &str,
    interface: Interface,
    log: Logger,
) -> Result<Box<dyn Component>, String> {
    match MODELS.iter().find(|m| m.guid() == guid) {
        Some(model) => Ok(model.instantiate(interface, log)),
        None => {
            let known: Vec<String> = MODELS
                .iter()
                .map(|m| format!("{}: \"{}\"", m.identifier(), m.guid()))
                .collect();
            Err(format!(
                "fmuGUID = \"{guid}\" does not match the GUID of any model description of this \
                 binary ({}); the binary and modelDescription.xml do not belong together",
                known.join(", ")
            ))
        }
    }
}
