//! The Rust names a generated module defines from the robot's: the module is
//! the robot name itself (validated snake_case), the model struct its
//! UpperCamelCase form. Every other item of the module has a fixed name, so
//! this is the one place where a user's name could collide with ours.

use quote::format_ident;

/// `name` as a binding of generated code: `_name` where the body does not
/// read it, so that an unused argument (or CPU-path proof) does not warn.
pub fn binding(name: &str, read: bool) -> proc_macro2::Ident {
    if read {
        format_ident!("{name}")
    } else {
        format_ident!("_{name}")
    }
}

/// Names the module defines or imports that a struct name could shadow, and
/// the Rust keywords that UpperCamelCase can produce.
const TAKEN: [&str; 7] = [
    "Matrix4",
    "SMatrix",
    "SVector",
    "Vector6",
    "Self",
    "Model",
    "InverseDynamicsDerivativesBody",
];

/// The module's unit struct name: the robot name in UpperCamelCase, with
/// `Robot` appended where that would be empty, a keyword, a name the module
/// imports, or all capitals (`d_o_f` would give `DOF`, `f` the `F` of the
/// CPU-path parameter: the module's constants and parameters are all capitals).
pub fn type_name(robot_name: &str) -> String {
    let camel: String = robot_name
        .split('_')
        .filter(|part| !part.is_empty())
        .map(|part| {
            let mut chars = part.chars();
            chars
                .next()
                .map(|first| first.to_ascii_uppercase().to_string() + chars.as_str())
                .unwrap_or_default()
        })
        .collect();
    let all_capitals = !camel.chars().any(|c| c.is_ascii_lowercase());
    if all_capitals || TAKEN.contains(&camel.as_str()) {
        camel + "Robot"
    } else {
        camel
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn type_names_are_upper_camel_case_and_never_shadow_the_module_s_names() {
        assert_eq!(type_name("phantom_omni"), "PhantomOmni");
        assert_eq!(type_name("ur5e"), "Ur5e");
        assert_eq!(type_name("s_vector"), "SVectorRobot");
        assert_eq!(type_name("__"), "Robot");
        assert_eq!(type_name("self_"), "SelfRobot");
        assert_eq!(type_name("f"), "FRobot");
        assert_eq!(type_name("d_o_f"), "DOFRobot");
        assert_eq!(type_name("puma560"), "Puma560");
    }
}
