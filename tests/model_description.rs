//! The generated model descriptions of both models: the checked-in copies are up to date, the
//! GUIDs are derived from the content, and the variable tables are consistent.

use std::collections::HashSet;

use clutch_fmu::instance::Model;
use clutch_fmu::models::cone::Cone;
use clutch_fmu::models::dog::Dog;
use clutch_fmu::variables::Causality;

fn checked_in_xml_is_up_to_date<M: Model>(file: &str) {
    let path = format!("{}/modelDescription/{file}", env!("CARGO_MANIFEST_DIR"));
    let checked_in = std::fs::read_to_string(&path).expect("the checked-in description exists");
    assert!(
        checked_in == M::description().xml,
        "modelDescription/{file} is stale: run \
         `cargo run --release -p clutch-pack -- --write-model-descriptions modelDescription`"
    );
}

#[test]
fn checked_in_descriptions_are_up_to_date() {
    checked_in_xml_is_up_to_date::<Cone>("Cone.xml");
    checked_in_xml_is_up_to_date::<Dog>("Dog.xml");
}

#[test]
fn the_two_models_have_different_guids() {
    assert_ne!(Cone::description().guid, Dog::description().guid);
}

#[test]
fn guid_is_a_content_hash() {
    guid_of::<Cone>();
    guid_of::<Dog>();
}

/// The GUID is an RFC 4122 name-based UUID: `{8-4-4-4-12}` hex digits, version 5 (SHA-1),
/// variant 10, and the one in the XML.
fn guid_of<M: Model>() {
    let d = M::description();
    let g = d.guid.as_str();
    assert!(d.xml.contains(&format!("guid=\"{g}\"")));
    let hex = g
        .strip_prefix('{')
        .and_then(|g| g.strip_suffix('}'))
        .expect("braced");
    let groups: Vec<&str> = hex.split('-').collect();
    assert_eq!(
        groups.iter().map(|p| p.len()).collect::<Vec<_>>(),
        [8, 4, 4, 4, 12],
        "{g}"
    );
    assert!(
        hex.chars().all(|c| c == '-' || c.is_ascii_hexdigit()),
        "{g}"
    );
    assert_eq!(&groups[2][..1], "5", "version 5: {g}");
    assert!(
        matches!(&groups[3][..1], "8" | "9" | "a" | "b"),
        "variant 10: {g}"
    );
    // Hashing the description without its guid reproduces it.
    let unsigned = d.xml.replace(g, "");
    assert_eq!(unsigned, d.unsigned_xml());
    let hash = format!("{{{}}}", uuid_v5(&unsigned));
    assert!(
        hash == g,
        "the interface of {id} changed: its GUID {g} is no longer the hash of its description; \
         write guid: \"{hash}\" into its ModelInfo (src/models/), then refresh the checked-in \
         descriptions",
        id = d.info.identifier
    );
}

/// The rule the GUIDs in `src/models/` follow (the library states them as literals, so that
/// the packer can find them in the binary): a v5 UUID of the description without its GUID,
/// in the OID namespace.
fn uuid_v5(text: &str) -> String {
    uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_OID, text.as_bytes()).to_string()
}

fn unique_and_dense<M: Model>() -> HashSet<String> {
    let vars = M::description().table.scalar_variables();
    let names: HashSet<_> = vars.iter().map(|v| v.name.clone()).collect();
    assert_eq!(names.len(), vars.len(), "unique names");
    for (i, v) in vars.iter().enumerate() {
        assert_eq!(v.value_reference as usize, i);
        assert!(!v.description.is_empty(), "{} has a description", v.name);
    }
    names
}

#[test]
fn names_and_value_references_are_unique_and_dense() {
    let names = unique_and_dense::<Cone>();
    assert!(names.contains("w_vector[10]") && names.contains("mu_kinetic_matrix[10,10]"));
    assert!(names.contains("mu_kinetic_matrix[2,3]"));
    let names = unique_and_dense::<Dog>();
    assert!(names.contains("temperature_vector[10]") && names.contains("T_max_vector[1]"));
}

fn names_of<M: Model>() -> HashSet<String> {
    M::description()
        .table
        .scalar_variables()
        .into_iter()
        .map(|v| v.name)
        .collect()
}

#[test]
fn dog_interface_of_interface_md_and_dog_md_is_declared() {
    let names = names_of::<Dog>();
    let expected = [
        "tau_R",
        "tau_H",
        "S",
        "x_S",
        "F_S",
        "Q_T",
        "w_R",
        "w_H",
        "phi_R",
        "phi_H",
        "w",
        "dphi",
        "tau",
        "X",
        "engaged",
        "locked",
        "mode",
        "F_linkage",
        "P_loss",
        "E_loss",
        "T",
        "J_R",
        "J_H",
        "w_R_start",
        "w_H_start",
        "w_tol",
        "v_threshold",
        "n_T",
        "torque_transmission_model",
        "w_threshold",
        "has_thermal_port",
        "teeth_mean_radius",
        "T_max_const",
        "interpolation_method",
        "extrapolation_method",
        "teeth_count",
        "delta_phi_backlash",
        "k_backlash",
        "C_backlash",
        "two_mode_shift_linkage_model",
        "tooth_height",
        "ring_hub_backlash",
        "shift_linkage_model",
        "enable_hard_stop",
        "k_hard_stop",
        "c_hard_stop",
        "translational_viscous_coefficient",
        "tooth_to_tooth_kinetic_friction_coefficient",
        "engaged_viscous_coefficient",
        "disengaged_viscous_coefficient",
        "v_static_contact_threshold",
        "F_static_contact_release_threshold",
        "linkage_travel_direction",
        "overlap_length_threshold",
        "delta_w_threshold",
        "k_engagement",
        "C_engagement",
        "delta_p_start",
        "initial_state",
        "delta_phi_start",
        "thermal_mass",
        "temperature_start",
    ];
    for name in expected {
        assert!(names.contains(name), "{name} is declared");
    }
    for table in ["temperature_vector", "T_max_vector"] {
        for i in 1..=10 {
            assert!(names.contains(&format!("{table}[{i}]")), "{table}[{i}]");
        }
    }
}

#[test]
fn interface_of_interface_md_is_declared() {
    let names = names_of::<Cone>();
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
    outputs_listed::<Cone>();
    outputs_listed::<Dog>();
}

fn outputs_listed<M: Model>() {
    let d = M::description();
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
