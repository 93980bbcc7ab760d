//! A chain written back as a robot file: a URDF of the chain (each body
//! placed by its joint's origin, its inertia in its link frame, the tool a
//! fixed link) and the robot YAML in the URDF form that names it and gives
//! what URDF cannot say (armature, friction offset, a single position
//! limit). Both front ends read them back to the same chain: the generator
//! (`robots/`, a build script) and the run-time loader.
//!
//! ```text
//! base --joint 1 (origin = placement 1, axis)--> <joint 1>_link --...--> <joint n>_link --fixed (tool)--> tool
//! ```

use crate::chain::{Body, Chain, JointKind, Placement};
use std::fmt::Write;

/// The robot YAML (named `name`, a robot name as the loader takes it:
/// snake_case ASCII; `header` its first lines, each written as a comment
/// whatever it holds) and the URDF it names (`urdf_name`, beside it).
pub fn robot_files(chain: &Chain, name: &str, header: &str, urdf_name: &str) -> (String, String) {
    (yaml(chain, name, header, urdf_name), urdf(chain, name))
}

/// The link a body's joint moves.
fn link_name(body: &Body) -> String {
    format!("{}_link", body.name)
}

/// The URDF of `chain`: every body, every number as f64 writes it exactly.
fn urdf(chain: &Chain, name: &str) -> String {
    let mut out = format!(
        "<?xml version=\"1.0\"?>\n<!-- {} -->\n<robot name=\"{}\">\n  <link name=\"base\"/>\n",
        xml_comment(&format!("written by projdyn from {}", chain.source)),
        xml(name)
    );
    let mut parent = "base".to_string();
    for body in &chain.bodies {
        let link = link_name(body);
        let limits = &body.limits;
        let both = limits.lower.zip(limits.upper);
        let kind = match (body.kind, both) {
            (JointKind::Revolute, Some(_)) => "revolute",
            (JointKind::Revolute, None) => "continuous",
            (JointKind::Prismatic, _) => "prismatic",
        };
        let _ = writeln!(
            out,
            "  <joint name=\"{}\" type=\"{kind}\">",
            xml(&body.name)
        );
        let _ = writeln!(
            out,
            "    <parent link=\"{}\"/>\n    <child link=\"{}\"/>",
            xml(&parent),
            xml(&link)
        );
        let _ = writeln!(out, "    {}", origin(&body.placement));
        let [x, y, z] = body.axis;
        let _ = writeln!(out, "    <axis xyz=\"{x:e} {y:e} {z:e}\"/>");
        // URDF reads a missing lower or upper as 0: a joint without both
        // says none here (the YAML gives a single one).
        let (effort, velocity) = (limits.effort.unwrap_or(0.0), limits.velocity.unwrap_or(0.0));
        match both {
            Some((lower, upper)) => {
                let _ = writeln!(
                    out,
                    "    <limit lower=\"{lower:e}\" upper=\"{upper:e}\" effort=\"{effort:e}\" velocity=\"{velocity:e}\"/>"
                );
            }
            None if body.kind == JointKind::Revolute
                && (limits.effort.is_some() || limits.velocity.is_some()) =>
            {
                let _ = writeln!(
                    out,
                    "    <limit effort=\"{effort:e}\" velocity=\"{velocity:e}\"/>"
                );
            }
            None => {}
        }
        let f = &body.actuator.friction;
        let _ = writeln!(
            out,
            "    <dynamics damping=\"{:e}\" friction=\"{:e}\"/>\n  </joint>",
            f.viscous, f.coulomb
        );
        let _ = writeln!(out, "  <link name=\"{}\">", xml(&link));
        let inertia = &body.inertia;
        // A massless body may still have rotational inertia (a rotor).
        if inertia.mass != 0.0 || inertia.about_com.iter().flatten().any(|v| *v != 0.0) {
            let [cx, cy, cz] = inertia.com;
            let i = &inertia.about_com;
            let _ = writeln!(
                out,
                "    <inertial>\n      <origin xyz=\"{cx:e} {cy:e} {cz:e}\" rpy=\"0 0 0\"/>\n      <mass value=\"{:e}\"/>\n      <inertia ixx=\"{:e}\" iyy=\"{:e}\" izz=\"{:e}\" ixy=\"{:e}\" ixz=\"{:e}\" iyz=\"{:e}\"/>\n    </inertial>",
                inertia.mass, i[0][0], i[1][1], i[2][2], i[0][1], i[0][2], i[1][2]
            );
        }
        out.push_str("  </link>\n");
        parent = link;
    }
    let _ = writeln!(
        out,
        "  <joint name=\"{}\" type=\"fixed\">\n    <parent link=\"{}\"/>\n    <child link=\"tool\"/>\n    {}\n  </joint>\n  <link name=\"tool\"/>\n</robot>",
        xml(&tool_joint_name(chain)),
        xml(&parent),
        origin(&chain.tool)
    );
    out
}

/// The fixed joint to the tool link: `tool`, or with `_` added until no
/// body's joint has the name.
fn tool_joint_name(chain: &Chain) -> String {
    let mut name = "tool".to_string();
    while chain.bodies.iter().any(|b| b.name == name) {
        name.push('_');
    }
    name
}

/// The robot YAML naming the URDF: gravity, and each joint's armature,
/// friction and any limit the URDF cannot hold.
fn yaml(chain: &Chain, name: &str, header: &str, urdf_name: &str) -> String {
    let [gx, gy, gz] = chain.gravity;
    let mut out = format!(
        "{}name: {}\ndescription: {}\nurdf: {}\ntip: tool\ngravity: [{gx:e}, {gy:e}, {gz:e}]\njoints:\n",
        comments(header),
        quoted(name),
        quoted(&format!("{} (written by projdyn from {})", chain.description, chain.source)),
        quoted(urdf_name)
    );
    for body in &chain.bodies {
        let (a, f) = (&body.actuator, &body.actuator.friction);
        let _ = write!(
            out,
            "  {}: {{armature: {:e}, friction: {{viscous: {:e}, coulomb: {:e}, offset: {:e}}}",
            quoted(&body.name),
            a.armature,
            f.viscous,
            f.coulomb,
            f.offset
        );
        let limits = &body.limits;
        if limits.lower.is_some() != limits.upper.is_some() {
            let (side, value) = match (limits.lower, limits.upper) {
                (Some(lower), _) => ("lower", lower),
                (_, Some(upper)) => ("upper", upper),
                _ => ("lower", 0.0),
            };
            let _ = write!(out, ", limits: {{{side}: {value:e}}}");
        }
        out.push_str("}\n");
    }
    out
}

/// `<origin xyz rpy>` of a placement, rpy as URDF composes it:
/// R = Rz(yaw) Ry(pitch) Rx(roll).
fn origin(placement: &Placement) -> String {
    let [x, y, z] = placement.translation;
    let [roll, pitch, yaw] = rpy(&placement.rotation);
    format!("<origin xyz=\"{x:e} {y:e} {z:e}\" rpy=\"{roll:e} {pitch:e} {yaw:e}\"/>")
}

/// Roll, pitch and yaw of a rotation; at pitch +-pi/2 (where only
/// roll - yaw or roll + yaw is defined) roll is 0.
fn rpy(r: &[[f64; 3]; 3]) -> [f64; 3] {
    let cos_pitch = r[0][0].hypot(r[1][0]);
    let pitch = (-r[2][0]).atan2(cos_pitch);
    if cos_pitch > 1e-12 {
        [r[2][1].atan2(r[2][2]), pitch, r[1][0].atan2(r[0][0])]
    } else {
        [0.0, pitch, (-r[0][1]).atan2(r[1][1])]
    }
}

/// Text as an XML attribute value.
fn xml(text: &str) -> String {
    xml_characters(text)
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

/// Text XML 1.0 can hold: a control character other than tab and line
/// breaks (which no XML document may contain, escaped or not) becomes the
/// replacement character.
fn xml_characters(text: &str) -> String {
    text.chars()
        .map(|c| match c {
            '\t' | '\n' | '\r' => c,
            c if c.is_control() => char::REPLACEMENT_CHARACTER,
            c => c,
        })
        .collect()
}

/// Text as the body of an XML comment, which may not hold `--` nor end in
/// `-`: a file path such as `runs--old/robot.yaml` stays readable.
fn xml_comment(text: &str) -> String {
    let mut out = xml_characters(text);
    while out.contains("--") {
        out = out.replace("--", "- -");
    }
    if out.ends_with('-') {
        out.push(' ');
    }
    out
}

/// `header` as YAML comment lines: each of its lines (a line break inside
/// a path included) starts with `#`, so no header ends up as content.
fn comments(header: &str) -> String {
    header
        .split(['\n', '\r'])
        .filter(|line| !line.is_empty())
        .map(|line| match line.starts_with('#') {
            true => format!("{line}\n"),
            false => format!("# {line}\n"),
        })
        .collect()
}

/// Text as a double-quoted YAML scalar.
fn quoted(text: &str) -> String {
    let mut out = String::from("\"");
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse::load_chain;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
    }

    /// Written and read back through a folder: the same chain, every
    /// placement, inertia, actuator and limit to rounding.
    fn round_trip(file: &str, tip: Option<&str>) {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let chain = load_chain(&root.join(file), file, tip).unwrap().chain;
        // One folder per file: the tests run in parallel.
        let folder = std::env::temp_dir().join(format!(
            "projdyn-robot-file-{}-{}",
            std::process::id(),
            file.replace(['/', '.'], "_")
        ));
        std::fs::create_dir_all(&folder).unwrap();
        let (yaml, urdf) = robot_files(&chain, "written", "# a test\n", "written.urdf");
        std::fs::write(folder.join("written.yaml"), &yaml).unwrap();
        std::fs::write(folder.join("written.urdf"), &urdf).unwrap();
        let back = load_chain(&folder.join("written.yaml"), "written.yaml", None);
        std::fs::remove_dir_all(&folder).unwrap();
        let back = back
            .unwrap_or_else(|e| panic!("{file}: {e}\n{yaml}\n{urdf}"))
            .chain;
        assert_eq!(back.name, "written");
        assert_eq!(back.dof(), chain.dof());
        assert_eq!(back.gravity, chain.gravity);
        let same = |a: &Placement, b: &Placement| {
            (0..3).all(|i| {
                close(a.translation[i], b.translation[i])
                    && (0..3).all(|j| close(a.rotation[i][j], b.rotation[i][j]))
            })
        };
        assert!(same(&back.tool, &chain.tool), "{file}: tool");
        for (a, b) in back.bodies.iter().zip(&chain.bodies) {
            assert_eq!(a.name, b.name);
            assert_eq!(a.kind, b.kind);
            assert!(
                same(&a.placement, &b.placement),
                "{file}: {} placement",
                a.name
            );
            assert!(
                (0..3).all(|i| close(a.axis[i], b.axis[i])),
                "{file}: {} axis",
                a.name
            );
            let (ia, ib) = (&a.inertia, &b.inertia);
            assert!(close(ia.mass, ib.mass));
            assert!((0..3).all(|i| close(ia.com[i], ib.com[i])));
            assert!(
                (0..3).all(|i| (0..3).all(|j| close(ia.about_com[i][j], ib.about_com[i][j]))),
                "{file}: {} {:?} against {:?}",
                a.name,
                ia.about_com,
                ib.about_com
            );
            assert_eq!(a.actuator, b.actuator, "{file}: {}", a.name);
            assert_eq!(a.limits, b.limits, "{file}: {}", a.name);
        }
    }

    #[test]
    fn every_bundled_robot_reads_back_as_the_chain_it_was_written_from() {
        for file in [
            "robots/panda.yaml",
            "robots/phantom_omni.yaml",
            "robots/planar_2r.yaml",
            "robots/planar_6r.yaml",
            "robots/puma560.yaml",
            "robots/scara.yaml",
        ] {
            round_trip(file, None);
        }
    }

    /// URDF chains: Franka's Panda as URDF, and a tree with an unaligned
    /// axis, fixed joints with rpy inside the chain, a prismatic joint, a
    /// locked branch (a camera) and fingers riding on the tool.
    #[test]
    fn urdf_chains_read_back_as_the_chain_they_were_written_from() {
        round_trip("robots/panda.urdf", None);
        round_trip("tests/urdf/tree.urdf", Some("tool"));
    }

    /// A header and a source path holding what YAML and XML give meaning
    /// to (a line break, `--`, a control character) are written as text:
    /// the files still read back.
    #[test]
    fn headers_names_and_paths_are_written_as_text() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let mut chain = load_chain(&root.join("robots/planar_2r.yaml"), "planar_2r.yaml", None)
            .unwrap()
            .chain;
        chain.source = "runs--old/robot-\u{7}.yaml--".to_string();
        let name = "arm_2";
        let header = "# fitted to samples\nof a second line.csv\n";
        let (yaml, urdf) = robot_files(&chain, name, header, "written.urdf");
        assert!(yaml.starts_with("# fitted to samples\n# of a second line.csv\nname: "));
        let comment = urdf
            .split("<!--")
            .nth(1)
            .unwrap()
            .split("-->")
            .next()
            .unwrap();
        assert!(
            !comment.contains("--") && !comment.contains('\u{7}'),
            "{comment}"
        );
        let folder =
            std::env::temp_dir().join(format!("projdyn-robot-file-text-{}", std::process::id()));
        std::fs::create_dir_all(&folder).unwrap();
        std::fs::write(folder.join("written.yaml"), &yaml).unwrap();
        std::fs::write(folder.join("written.urdf"), &urdf).unwrap();
        let back = load_chain(&folder.join("written.yaml"), "written.yaml", None);
        std::fs::remove_dir_all(&folder).unwrap();
        let back = back.unwrap_or_else(|e| panic!("{e}\n{yaml}\n{urdf}")).chain;
        assert_eq!(back.name, name);
        assert_eq!(back.dof(), 2);
    }

    #[test]
    fn rpy_gives_back_rotations_at_and_away_from_gimbal_lock() {
        use crate::parse::urdf::rpy_rotation;
        let half = std::f64::consts::FRAC_PI_2;
        for angles in [
            [0.3, -1.1, 2.9],
            [-2.0, 0.4, -0.7],
            [0.5, half, 0.2],
            [0.5, -half, -1.2],
            [half, 0.0, half],
            [0.0, 0.0, 0.0],
        ] {
            let r = rpy_rotation(angles);
            let back = rpy_rotation(rpy(&r));
            for i in 0..3 {
                for j in 0..3 {
                    assert!((r[i][j] - back[i][j]).abs() < 1e-14, "{angles:?}");
                }
            }
        }
    }

    #[test]
    fn names_are_escaped_for_xml_and_yaml() {
        assert_eq!(xml("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
        assert_eq!(quoted("say \"hi\"\\"), "\"say \\\"hi\\\"\\\\\"");
    }
}
