//! The `modelDescription.xml` generator (FMI 2.0 chapter 2.2), written from a model's variable
//! table with serde and quick-xml, and the GUID derived from its content.
//!
//! The GUID is a name-based (v5) UUID, in the OID namespace, of the description with an empty
//! guid attribute: any change to the interface changes it, and two models never share one.
//! Each model states it as a literal ([`ModelInfo::guid`]), which the built library holds and
//! `fmi2Instantiate` compares with; `tests/model_description.rs` and the packer recompute it
//! from the description and refuse a literal that no longer matches, and the packer refuses a
//! binary that does not hold the GUID of the description it packs (a stale library).

mod xml;

use crate::logging::CATEGORIES;
use crate::variables::{Causality, Field, Kind, Quantity, Unit, Value, Variability, VariableTable};

/// What a model states about itself beyond its variables.
pub struct ModelInfo<V: 'static> {
    /// `modelIdentifier`: the shared library's file name and the FMU's name.
    pub identifier: &'static str,
    /// `modelName`.
    pub name: &'static str,
    /// `guid`, the `fmuGUID` that `fmi2Instantiate` accepts: the content hash of the
    /// description (see the [module](self)), written out so that it is in the binary. After a
    /// change to the interface, `tests/model_description.rs` fails and names the new value.
    pub guid: &'static str,
    pub description: &'static str,
    pub fields: &'static [Field<V>],
    pub default_experiment: DefaultExperiment,
    /// What Model Exchange needs (every model offers it beside Co-Simulation).
    pub exchange: ExchangeInfo,
}

/// What a model offering Model Exchange (FMI 2.0 chapter 3) states beyond its variables.
#[derive(Clone, Copy, Debug)]
pub struct ExchangeInfo {
    /// The continuous states in the order of the state vector, by the names of their
    /// variables; each one's derivative is the variable named `der(<state>)` ([`derivative`]).
    pub states: &'static [&'static str],
    /// `numberOfEventIndicators`: as many as the model's discrete state can use at once.
    pub event_indicators: usize,
    /// The inputs and states each output and each derivative depends on directly (FMI 2.0
    /// section 2.2.8), by name: the `dependencies` of `<Outputs>` and `<Derivatives>`.
    pub dependencies: &'static [(&'static str, Knowns)],
}

/// What an unknown depends on ([`ExchangeInfo::dependencies`]).
#[derive(Clone, Copy, Debug)]
pub enum Knowns {
    /// These inputs and states, by name.
    These(&'static [&'static str]),
    /// Every input and every state (a superset, as the standard allows).
    Every,
}

/// The name of the derivative's variable of the state `state`.
pub fn derivative(state: &str) -> String {
    format!("der({state})")
}

/// `<DefaultExperiment>`: what `fmpy simulate` runs with nothing set.
#[derive(Clone, Copy, Debug)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub tolerance: f64,
}

/// A model's description: its variable table, the XML and the GUID.
pub struct Description<V: 'static> {
    pub info: &'static ModelInfo<V>,
    pub table: VariableTable<V>,
    pub guid: String,
    pub xml: String,
}

impl<V: Default + 'static> Description<V> {
    pub fn new(info: &'static ModelInfo<V>) -> Description<V> {
        let table = VariableTable::new(info.fields);
        let xml = xml::write(&document(info, &table, info.guid));
        Description {
            info,
            table,
            guid: info.guid.to_owned(),
            xml,
        }
    }

    /// The description with an empty guid attribute, which the GUID is the hash of.
    pub fn unsigned_xml(&self) -> String {
        xml::write(&document(self.info, &self.table, ""))
    }
}

fn document<V: Default + 'static>(
    info: &ModelInfo<V>,
    table: &VariableTable<V>,
    guid: &str,
) -> xml::Document {
    let variables = table.scalar_variables();
    let mut quantities: Vec<&'static Quantity> = Vec::new();
    let mut enums: Vec<&'static crate::variables::EnumType> = Vec::new();
    for field in info.fields {
        match field.meta.kind {
            Kind::Real {
                quantity: Some(q), ..
            } if !quantities.iter().any(|k| std::ptr::eq(*k, q)) => quantities.push(q),
            Kind::Enumeration(e) if !enums.iter().any(|k| std::ptr::eq(*k, e)) => enums.push(e),
            _ => {}
        }
    }
    let mut units: Vec<&'static Unit> = Vec::new();
    for q in &quantities {
        if !units.iter().any(|u| std::ptr::eq(*u, q.unit)) {
            units.push(q.unit);
        }
    }
    // ModelStructure indices are 1-based positions in ModelVariables.
    let indices_of = |causality: Causality| -> Vec<usize> {
        variables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.meta.causality == causality)
            .map(|(i, _)| i + 1)
            .collect()
    };
    let (outputs, inputs) = (indices_of(Causality::Output), indices_of(Causality::Input));
    let index = |name: &str| {
        variables
            .iter()
            .position(|v| v.name == name)
            .map(|i| i + 1)
            .unwrap_or_else(|| panic!("{}: no variable {name}", info.identifier))
    };
    let exchange = &info.exchange;
    // The states and their derivatives, by index, in the state vector's order.
    let (states, derivatives): (Vec<usize>, Vec<usize>) = exchange
        .states
        .iter()
        .map(|state| (index(state), index(&derivative(state))))
        .unzip();
    // A derivative's variable names its state (`derivative` attribute).
    let state_of = |i: usize| derivatives.iter().position(|&d| d == i).map(|k| states[k]);
    // In Model Exchange an output is a function of the inputs and states at the time set
    // (the torque of a locked clutch is the required torque, from the external torques): the
    // lists the model gives. They hold for Co-Simulation too, where an output is the value at
    // the communication point and depends on no input before the next fmi2DoStep (there they
    // name more than an output depends on).
    let dependencies = |i: usize| {
        let name = &variables[i - 1].name;
        let (_, knowns) = exchange
            .dependencies
            .iter()
            .find(|(unknown, _)| unknown == name)
            .unwrap_or_else(|| panic!("{}: no dependencies of {name}", info.identifier));
        let mut known: Vec<usize> = match knowns {
            Knowns::These(names) => names.iter().map(|k| index(k)).collect(),
            Knowns::Every => inputs.iter().chain(&states).copied().collect(),
        };
        known.sort_unstable();
        Some(
            known
                .iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(" "),
        )
    };
    // FMI 2.0 section 2.2.8: the outputs, the state derivatives and the states (those that are
    // no outputs, a Model Exchange state kept in a local variable, count too).
    let mut initial: Vec<usize> = outputs
        .iter()
        .chain(&derivatives)
        .chain(&states)
        .copied()
        .collect();
    initial.sort_unstable();
    initial.dedup();
    let unknowns = |list: &[usize], deps: &dyn Fn(usize) -> Option<String>| xml::Unknowns {
        unknowns: list
            .iter()
            .map(|&index| xml::Unknown {
                index,
                dependencies: deps(index),
            })
            .collect(),
    };

    let capabilities = xml::Capabilities {
        can_be_instantiated_only_once_per_process: false,
        can_not_use_memory_management_functions: true,
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        provides_directional_derivative: false,
    };
    xml::Document {
        fmi_version: "2.0",
        model_name: info.name,
        guid: guid.to_owned(),
        description: info.description,
        author: "clutch-fmu developers",
        version: env!("CARGO_PKG_VERSION"),
        copyright: "Copyright (c) 2026 the clutch-fmu developers",
        license: "MIT OR Apache-2.0",
        generation_tool: concat!("clutch-fmu ", env!("CARGO_PKG_VERSION")),
        variable_naming_convention: "structured",
        number_of_event_indicators: u32::try_from(exchange.event_indicators)
            .expect("fewer than 2^32 indicators"),
        model_exchange: xml::ModelExchange {
            model_identifier: info.identifier,
            needs_execution_tool: false,
            completed_integrator_step_not_needed: true,
            capabilities,
        },
        co_simulation: xml::CoSimulation {
            model_identifier: info.identifier,
            needs_execution_tool: false,
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
            can_run_asynchronuously: false,
            capabilities,
        },
        unit_definitions: xml::UnitDefinitions {
            units: units.iter().map(|u| xml::Unit::from(*u)).collect(),
        },
        type_definitions: xml::TypeDefinitions {
            types: quantities
                .iter()
                .map(|q| xml::SimpleType::real(q))
                .chain(enums.iter().map(|e| xml::SimpleType::enumeration(e)))
                .collect(),
        },
        log_categories: xml::LogCategories {
            categories: CATEGORIES
                .iter()
                .map(|(name, description)| xml::Category { name, description })
                .collect(),
        },
        default_experiment: xml::DefaultExperiment {
            start_time: info.default_experiment.start_time,
            stop_time: info.default_experiment.stop_time,
            tolerance: info.default_experiment.tolerance,
            step_size: info.default_experiment.step_size,
        },
        model_variables: xml::ModelVariables {
            variables: variables
                .iter()
                .enumerate()
                .map(|(i, v)| scalar_variable(v, state_of(i + 1)))
                .collect(),
        },
        model_structure: xml::ModelStructure {
            outputs: unknowns(&outputs, &dependencies),
            derivatives: unknowns(&derivatives, &dependencies),
            // Every output (and derivative) is calculated during initialization from the
            // parameters and the inputs; absent dependencies state exactly that (depends on
            // all knowns).
            initial_unknowns: unknowns(&initial, &|_| None),
        },
    }
}

/// The XML of variable `v`; `derivative_of` is the index of the state it is the derivative
/// of, if it is one.
fn scalar_variable(
    v: &crate::variables::ScalarVariable<'_>,
    derivative_of: Option<usize>,
) -> xml::ScalarVariable {
    let causality = match v.meta.causality {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    };
    let variability = match v.meta.variability {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    };
    // Outputs and derivatives are calculated and carry no start value; parameters and
    // inputs do.
    let has_start = matches!(v.meta.causality, Causality::Parameter | Causality::Input);
    let ty = match (v.meta.kind, v.start) {
        (Kind::Real { quantity, min, max }, Value::Real(start)) => xml::TypeElement::Real {
            declared_type: quantity.map(|q| q.name),
            unit: quantity.map(|q| q.unit.name),
            display_unit: quantity.and_then(|q| q.display_unit),
            min,
            max,
            start: has_start.then_some(start),
            derivative: derivative_of,
        },
        (Kind::Integer { min, max }, Value::Integer(start)) => xml::TypeElement::Integer {
            min,
            max,
            start: has_start.then_some(start),
        },
        (Kind::Boolean, Value::Boolean(start)) => xml::TypeElement::Boolean {
            start: has_start.then_some(start),
        },
        (Kind::Enumeration(e), Value::Integer(start)) => xml::TypeElement::Enumeration {
            declared_type: e.name,
            start: has_start.then_some(start),
        },
        _ => unreachable!("the storage type of {} matches its kind", v.name),
    };
    xml::ScalarVariable {
        name: v.name.clone(),
        value_reference: v.value_reference,
        description: v.description.to_owned(),
        causality,
        variability,
        ty,
    }
}
