//! The generated model descriptions of every registered model (`clutch_fmu::models::MODELS`):
//! the checked-in copies are up to date, the GUIDs are derived from the content, and the
//! variable tables are consistent.

use std::collections::HashSet;

use clutch_fmu::instance::Model;
use clutch_fmu::models::cone::Cone;
use clutch_fmu::models::dog::Dog;
use clutch_fmu::models::{MODELS, Registered};
use clutch_fmu::variables::Causality;

const REFRESH: &str =
    "cargo run --release -p clutch-pack -- --write-model-descriptions modelDescription";

/// `modelDescription/<modelIdentifier>.xml` of every registered model is its description, and
/// no other file is there.
#[test]
fn checked_in_descriptions_are_up_to_date() {
    let dir = format!("{}/modelDescription", env!("CARGO_MANIFEST_DIR"));
    for m in MODELS {
        let file = format!("{}.xml", m.identifier());
        let checked_in = std::fs::read_to_string(format!("{dir}/{file}"))
            .unwrap_or_else(|e| panic!("modelDescription/{file}: {e}: run `{REFRESH}`"));
        assert!(
            checked_in == m.xml(),
            "modelDescription/{file} is stale: run `{REFRESH}`"
        );
    }
    let expected: HashSet<String> = MODELS
        .iter()
        .map(|m| format!("{}.xml", m.identifier()))
        .collect();
    for entry in std::fs::read_dir(&dir).expect("modelDescription/ exists") {
        let name = entry.expect("a directory entry").file_name();
        let name = name.to_string_lossy();
        assert!(
            expected.contains(name.as_ref()),
            "modelDescription/{name} is the description of no registered model"
        );
    }
}

#[test]
fn the_registered_models_have_distinct_identifiers_and_guids() {
    let identifiers: HashSet<&str> = MODELS.iter().map(|m| m.identifier()).collect();
    let guids: HashSet<&str> = MODELS.iter().map(|m| m.guid()).collect();
    assert_eq!(identifiers.len(), MODELS.len(), "identifiers");
    assert_eq!(guids.len(), MODELS.len(), "GUIDs");
    for m in MODELS {
        assert_eq!(
            clutch_fmu::models::find(m.identifier()).map(Registered::guid),
            Some(m.guid())
        );
    }
}

#[test]
fn guid_is_a_content_hash() {
    for m in MODELS {
        guid_of(m);
    }
}

/// The GUID is an RFC 4122 name-based UUID: `{8-4-4-4-12}` hex digits, version 5 (SHA-1),
/// variant 10, and the one in the XML.
fn guid_of(m: &dyn Registered) {
    let (g, xml) = (m.guid(), m.xml());
    assert!(xml.contains(&format!("guid=\"{g}\"")));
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
    let unsigned = xml.replace(g, "");
    assert_eq!(unsigned, m.unsigned_xml());
    let hash = format!("{{{}}}", uuid_v5(&unsigned));
    assert!(
        hash == g,
        "the interface of {id} changed: its GUID {g} is no longer the hash of its description; \
         write guid: \"{hash}\" into its ModelInfo (src/models/), then refresh the checked-in \
         descriptions",
        id = m.identifier()
    );
}

/// The rule the GUIDs in `src/models/` follow (the library states them as literals, so that
/// the packer can find them in the binary): a v5 UUID of the description without its GUID,
/// in the OID namespace.
fn uuid_v5(text: &str) -> String {
    uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_OID, text.as_bytes()).to_string()
}

#[test]
fn names_and_value_references_are_unique_and_dense() {
    for m in MODELS {
        let vars = m.variables();
        let id = m.identifier();
        let names: HashSet<_> = vars.iter().map(|v| v.name.clone()).collect();
        assert_eq!(names.len(), vars.len(), "{id}: unique names");
        for (i, v) in vars.iter().enumerate() {
            assert_eq!(v.value_reference as usize, i, "{id}");
            assert!(
                !v.description.is_empty(),
                "{id}: {} has a description",
                v.name
            );
            assert_eq!(m.variable_name(v.value_reference), Some(v.name.clone()));
        }
        let past = u32::try_from(vars.len()).expect("fewer than 2^32 variables");
        assert_eq!(m.variable_name(past), None, "{id}");
    }
    // The array elements are scalars of their own.
    let names = names_of::<Cone>();
    assert!(names.contains("w_vector[10]") && names.contains("mu_kinetic_matrix[10,10]"));
    assert!(names.contains("mu_kinetic_matrix[2,3]"));
    let names = names_of::<Dog>();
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
    for m in MODELS {
        outputs_listed(m);
    }
}

fn outputs_listed(m: &dyn Registered) {
    let vars = m.variables();
    let outputs: Vec<usize> = (1..=vars.len())
        .filter(|&i| vars[i - 1].meta.causality == Causality::Output)
        .collect();
    let section = m
        .xml()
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
    assert_eq!(listed, outputs, "{}", m.identifier());
}
