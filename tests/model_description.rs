//! The generated model description: the checked-in copy is up to date, the GUID is derived
//! from the content, and the variable table is consistent.

use std::collections::HashSet;

use clutch_fmu::instance::Model;
use clutch_fmu::models::cone::Cone;
use clutch_fmu::variables::Causality;

#[test]
fn checked_in_cone_xml_is_up_to_date() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription/Cone.xml");
    let checked_in = std::fs::read_to_string(path).expect("modelDescription/Cone.xml exists");
    assert!(
        checked_in == Cone::description().xml,
        "modelDescription/Cone.xml is stale: run \
         `cargo run --release --bin pack -- --write-model-descriptions modelDescription`"
    );
}

#[test]
fn guid_is_a_content_hash() {
    let d = Cone::description();
    let g = &d.guid;
    assert!(
        g.starts_with('{') && g.ends_with('}') && g.len() == 38,
        "{g}"
    );
    assert!(d.xml.contains(&format!("guid=\"{g}\"")));
    // Hashing the description without its guid reproduces it.
    let unsigned = d.xml.replace(g.as_str(), "");
    let uuid = uuid_v5(&unsigned);
    assert_eq!(&format!("{{{uuid}}}"), g);
}

fn uuid_v5(text: &str) -> String {
    // Same construction as the generator, spelled out: a v5 UUID in the OID namespace.
    uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_OID, text.as_bytes()).to_string()
}

#[test]
fn names_and_value_references_are_unique_and_dense() {
    let vars = Cone::description().table.scalar_variables();
    let names: HashSet<_> = vars.iter().map(|v| v.name.clone()).collect();
    assert_eq!(names.len(), vars.len(), "unique names");
    for (i, v) in vars.iter().enumerate() {
        assert_eq!(v.value_reference as usize, i);
        assert!(!v.description.is_empty(), "{} has a description", v.name);
    }
    assert!(names.contains("w_vector[10]") && names.contains("mu_kinetic_matrix[10,10]"));
    assert!(names.contains("mu_kinetic_matrix[2,3]"));
}

#[test]
fn interface_of_interface_md_is_declared() {
    let names: HashSet<String> = Cone::description()
        .table
        .scalar_variables()
        .into_iter()
        .map(|v| v.name)
        .collect();
    let expected = [
        "tau_B",
        "tau_F",
        "N",
        "F_S",
        "Q_H",
        "w_B",
        "w_F",
        "phi_B",
        "phi_F",
        "w",
        "tau",
        "tau_K",
        "tau_S",
        "F_N",
        "mode",
        "locked",
        "engaged",
        "P_loss",
        "E_loss",
        "T",
        "X",
        "J_B",
        "J_F",
        "w_B_start",
        "w_F_start",
        "d_o",
        "d_i",
        "alpha",
        "shift_linkage_model",
        "friction_model",
        "mu_static",
        "mu_kinetic",
        "w_tol",
        "F_threshold",
        "c_visc",
        "n_w",
        "n_T",
        "interpolation_method",
        "extrapolation_method",
        "initial_state",
        "thermal_mass",
        "temperature_start",
        "delta_p_start",
        "ring_hub_backlash",
        "k_hard_stop",
        "c_hard_stop",
        "translational_viscous_coefficient",
        "enable_hard_stop",
        "linkage_travel_direction",
    ];
    for name in expected {
        assert!(names.contains(name), "{name} is declared");
    }
    for table in [
        "w_vector",
        "mu_kinetic_w_vector",
        "temperature_vector",
        "mu_static_T_vector",
        "mu_kinetic_T_vector",
    ] {
        for i in 1..=10 {
            assert!(names.contains(&format!("{table}[{i}]")), "{table}[{i}]");
        }
    }
}

#[test]
fn model_structure_lists_exactly_the_outputs() {
    let d = Cone::description();
    let vars = d.table.scalar_variables();
    let outputs: Vec<usize> = (1..=vars.len())
        .filter(|&i| vars[i - 1].meta.causality == Causality::Output)
        .collect();
    let section = d
        .xml
        .split("<Outputs>")
        .nth(1)
        .unwrap()
        .split("</Outputs>")
        .next()
        .unwrap();
    let listed: Vec<usize> = section
        .split("index=\"")
        .skip(1)
        .map(|s| s.split('"').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(listed, outputs);
}
