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
    let outputs: Vec<usize> = variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.meta.causality == Causality::Output)
        .map(|(i, _)| i + 1)
        .collect();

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
        number_of_event_indicators: 0,
        co_simulation: xml::CoSimulation {
            model_identifier: info.identifier,
            needs_execution_tool: false,
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: false,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: false,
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
            variables: variables.iter().map(scalar_variable).collect(),
        },
        model_structure: xml::ModelStructure {
            // Outputs are the values at the communication point, computed by the last step:
            // setting an input changes none of them before the next fmi2DoStep, so no output
            // depends directly on an input (empty dependency lists).
            outputs: xml::Unknowns {
                unknowns: outputs
                    .iter()
                    .map(|&index| xml::Unknown {
                        index,
                        dependencies: Some(String::new()),
                    })
                    .collect(),
            },
            // Every output is calculated during initialization from the parameters and the
            // inputs; absent dependencies state exactly that (depends on all knowns).
            initial_unknowns: xml::Unknowns {
                unknowns: outputs
                    .iter()
                    .map(|&index| xml::Unknown {
                        index,
                        dependencies: None,
                    })
                    .collect(),
            },
        },
    }
}

fn scalar_variable(v: &crate::variables::ScalarVariable<'_>) -> xml::ScalarVariable {
    let causality = match v.meta.causality {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
    };
    let variability = match v.meta.variability {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    };
    // Outputs are calculated and carry no start value; parameters and inputs do.
    let has_start = v.meta.causality != Causality::Output;
    let ty = match (v.meta.kind, v.start) {
        (Kind::Real { quantity, min, max }, Value::Real(start)) => xml::TypeElement::Real {
            declared_type: quantity.map(|q| q.name),
            unit: quantity.map(|q| q.unit.name),
            display_unit: quantity.and_then(|q| q.display_unit),
            min,
            max,
            start: has_start.then_some(start),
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
