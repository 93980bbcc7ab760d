//! The URDF front end. The Panda written as URDF generates the same M, b, g,
//! tau, pose and J as its DH table (armature and friction, which only the
//! URDF form's robot file adds, taken out); a tree with every rule of the
//! front end in it (fixed joints with rpy, unaligned and non-unit axes, a
//! locked side branch, a gripper with a mimic finger beyond the tip, links
//! without inertials) has the M, g and tool pose that an independent
//! evaluation of all its links gives; bad URDFs get one line each; mutated
//! URDFs never panic.

use crate::assert_close;
use nalgebra::{DVector, Matrix3, Matrix4, Rotation3, SVector, Unit, Vector3};
use projdyn::RobotModel;
use projdyn_codegen::chain::Chain;
use projdyn_codegen::parse::load_chain;
use projdyn_codegen::{generate_file, reference, Options};
use projdyn_robots::panda;
use projdyn_tests::fixtures::panda_urdf;
use projdyn_tests::{load, mutate, workspace, Rng};
use std::collections::HashMap;

#[test]
fn the_panda_as_urdf_and_as_a_dh_table_agree_to_1e_12() {
    let urdf = load("tests/fixtures/panda_urdf.yaml");
    let armature = SVector::<f64, 7>::from_fn(|i, _| urdf.bodies[i].actuator.armature);
    assert!(
        armature.iter().all(|&a| a > 0.0),
        "the URDF form adds armature"
    );
    let mut rng = Rng::new(0x0dd);
    for state in 0..1000 {
        let q: SVector<f64, 7> = rng.joint_vector(&urdf, 1.0);
        let qd: SVector<f64, 7> = rng.joint_vector(&urdf, 0.7);
        let qdd: SVector<f64, 7> = rng.joint_vector(&urdf, 1.5);
        let (a, b) = (panda::Panda, panda_urdf::PandaUrdf);
        let close = |what: &str, got: &[f64], want: &[f64]| {
            assert_close!("panda_urdf", what, state, got, want, 1e-12);
        };
        close(
            "forward_kinematics",
            b.forward_kinematics(&q).as_slice(),
            a.forward_kinematics(&q).as_slice(),
        );
        close(
            "jacobian",
            b.jacobian(&q).as_slice(),
            a.jacobian(&q).as_slice(),
        );
        close(
            "jacobian_dot_qd",
            b.jacobian_dot_qd(&q, &qd).as_slice(),
            a.jacobian_dot_qd(&q, &qd).as_slice(),
        );
        let rigid_m = b.mass_matrix(&q) - nalgebra::SMatrix::<f64, 7, 7>::from_diagonal(&armature);
        close(
            "M - armature",
            rigid_m.as_slice(),
            a.mass_matrix(&q).as_slice(),
        );
        close(
            "b",
            b.coriolis(&q, &qd).as_slice(),
            a.coriolis(&q, &qd).as_slice(),
        );
        close("g", b.gravity(&q).as_slice(), a.gravity(&q).as_slice());
        let rigid_tau =
            b.inverse_dynamics(&q, &qd, &qdd) - armature.component_mul(&qdd) - b.friction(&qd);
        close(
            "tau - armature qdd - friction",
            rigid_tau.as_slice(),
            a.inverse_dynamics(&q, &qd, &qdd).as_slice(),
        );
    }
}

#[test]
fn the_panda_urdf_carries_its_limits_and_the_robot_file_s_actuators() {
    let limits = panda_urdf::POSITION_LIMITS;
    assert_eq!(limits, panda::POSITION_LIMITS);
    assert_eq!(panda_urdf::EFFORT_LIMITS, panda::EFFORT_LIMITS);
    assert_eq!(panda_urdf::VELOCITY_LIMITS, panda::VELOCITY_LIMITS);
    let qd = SVector::<f64, 7>::from([0.5, -0.5, 0.0, 0.0, 1.0, 0.0, 0.0]);
    let friction = panda_urdf::friction(&qd);
    assert_eq!(friction[0], 0.2 * 0.5 + 0.4);
    assert_eq!(friction[1], -(0.2 * 0.5 + 0.4));
    assert_eq!(friction[2], 0.0, "sgn(0) = 0");
    assert_eq!(friction[3], -0.05, "the offset acts at rest");
    assert_eq!(panda_urdf::JOINT_NAMES[0], "panda_joint1");
}

/// A link with mass: its frame in the root frame, its mass, and its centre
/// of mass and inertia in its own frame.
type MassiveLink = (Matrix4<f64>, f64, Vector3<f64>, Matrix3<f64>);

/// An independent reading of a URDF tree: every link's frame in the root
/// frame at a configuration (the named movable joints at their values, every
/// other joint at zero), and its inertial data.
struct Links {
    links: Vec<MassiveLink>,
    tip: Matrix4<f64>,
}

fn numbers(text: Option<&str>, default: [f64; 3]) -> [f64; 3] {
    match text {
        None => default,
        Some(t) => {
            let v: Vec<f64> = t.split_whitespace().map(|w| w.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        }
    }
}

fn origin_of(node: roxmltree::Node) -> Matrix4<f64> {
    let origin = node.children().find(|n| n.has_tag_name("origin"));
    let xyz = numbers(origin.and_then(|o| o.attribute("xyz")), [0.0; 3]);
    let [r, p, y] = numbers(origin.and_then(|o| o.attribute("rpy")), [0.0; 3]);
    let rotation = Rotation3::from_axis_angle(&Vector3::z_axis(), y)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), p)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), r);
    let mut t = rotation.to_homogeneous();
    t.fixed_view_mut::<3, 1>(0, 3)
        .copy_from(&Vector3::from(xyz));
    t
}

fn read_links(text: &str, tip: &str, q: &HashMap<String, f64>) -> Links {
    let doc = roxmltree::Document::parse(text).unwrap();
    let robot = doc.root_element();
    let joints: Vec<roxmltree::Node> = robot
        .children()
        .filter(|n| n.has_tag_name("joint"))
        .collect();
    let link_of = |joint: &roxmltree::Node, role: &str| {
        let node = joint.children().find(|n| n.has_tag_name(role)).unwrap();
        node.attribute("link").unwrap().to_string()
    };
    let mut world: HashMap<String, Matrix4<f64>> = HashMap::new();
    let children: Vec<String> = joints.iter().map(|j| link_of(j, "child")).collect();
    let root = robot
        .children()
        .filter(|n| n.has_tag_name("link"))
        .map(|n| n.attribute("name").unwrap().to_string())
        .find(|name| !children.contains(name))
        .unwrap();
    world.insert(root, Matrix4::identity());
    while world.len() <= joints.len() {
        for joint in &joints {
            let (parent, child) = (link_of(joint, "parent"), link_of(joint, "child"));
            let Some(&parent_frame) = world.get(&parent) else {
                continue;
            };
            if world.contains_key(&child) {
                continue;
            }
            let value = q
                .get(joint.attribute("name").unwrap())
                .copied()
                .unwrap_or(0.0);
            let axis = numbers(
                joint
                    .children()
                    .find(|n| n.has_tag_name("axis"))
                    .and_then(|a| a.attribute("xyz")),
                [1.0, 0.0, 0.0],
            );
            let axis = Unit::new_normalize(Vector3::from(axis));
            let motion = match joint.attribute("type").unwrap() {
                "revolute" | "continuous" => {
                    Rotation3::from_axis_angle(&axis, value).to_homogeneous()
                }
                "prismatic" => Matrix4::new_translation(&(axis.into_inner() * value)),
                _ => Matrix4::identity(),
            };
            world.insert(child, parent_frame * origin_of(*joint) * motion);
        }
    }
    let mut links = Vec::new();
    for link in robot.children().filter(|n| n.has_tag_name("link")) {
        let Some(inertial) = link.children().find(|n| n.has_tag_name("inertial")) else {
            continue;
        };
        let mass: f64 = inertial
            .children()
            .find(|n| n.has_tag_name("mass"))
            .and_then(|m| m.attribute("value"))
            .unwrap()
            .parse()
            .unwrap();
        let node = inertial
            .children()
            .find(|n| n.has_tag_name("inertia"))
            .unwrap();
        let get = |a: &str| -> f64 { node.attribute(a).unwrap().parse().unwrap() };
        let frame = origin_of(inertial);
        let r = frame.fixed_view::<3, 3>(0, 0).into_owned();
        let tensor = Matrix3::new(
            get("ixx"),
            get("ixy"),
            get("ixz"),
            get("ixy"),
            get("iyy"),
            get("iyz"),
            get("ixz"),
            get("iyz"),
            get("izz"),
        );
        let com = frame.fixed_view::<3, 1>(0, 3).into_owned();
        let name = link.attribute("name").unwrap();
        links.push((world[name], mass, com, r * tensor * r.transpose()));
    }
    Links {
        links,
        tip: world[tip],
    }
}

/// Kinetic and potential energy of every link, rates by central differences along qd.
fn energies(
    text: &str,
    tip: &str,
    chain: &Chain,
    q: &DVector<f64>,
    qd: &DVector<f64>,
) -> (f64, f64) {
    let at = |q: &DVector<f64>| {
        let values: HashMap<String, f64> = chain
            .bodies
            .iter()
            .zip(q.iter())
            .map(|(b, &v)| (b.name.clone(), v))
            .collect();
        read_links(text, tip, &values)
    };
    let h = 1e-6;
    let (now, ahead, behind) = (at(q), at(&(q + qd * h)), at(&(q - qd * h)));
    let gravity = Vector3::from(chain.gravity);
    let (mut kinetic, mut potential) = (0.0, 0.0);
    for i in 0..now.links.len() {
        let (t, m, c, inertia) = &now.links[i];
        let com = |t: &Matrix4<f64>| (t * c.push(1.0)).xyz();
        let rotation = |t: &Matrix4<f64>| t.fixed_view::<3, 3>(0, 0).into_owned();
        let v = (com(&ahead.links[i].0) - com(&behind.links[i].0)) / (2.0 * h);
        let w_skew = (rotation(&ahead.links[i].0) - rotation(&behind.links[i].0)) / (2.0 * h)
            * rotation(t).transpose();
        let w = Vector3::new(w_skew[(2, 1)], w_skew[(0, 2)], w_skew[(1, 0)]);
        let world_inertia = rotation(t) * inertia * rotation(t).transpose();
        kinetic += 0.5 * m * v.norm_squared() + 0.5 * w.dot(&(world_inertia * w));
        potential -= m * gravity.dot(&com(t));
    }
    (kinetic, potential)
}

#[test]
fn a_urdf_tree_has_the_dynamics_of_all_its_links() {
    let file = "tests/urdf/tree.urdf";
    let text = std::fs::read_to_string(workspace().join(file)).unwrap();
    let chain = load_chain(&workspace().join(file), file, Some("tool"))
        .unwrap()
        .chain;
    let names: Vec<&str> = chain.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(
        names,
        ["shoulder", "elbow", "slide"],
        "the movable joints on the path"
    );
    assert_eq!(chain.bodies[0].actuator.friction.viscous, 0.3);
    assert_eq!(
        chain.bodies[0].limits.lower, None,
        "a continuous joint has no position limits"
    );
    assert_eq!(chain.bodies[0].limits.effort, Some(50.0));
    let mut rng = Rng::new(0x7ee);
    for state in 0..50 {
        let q = DVector::from_fn(3, |_, _| rng.uniform(-2.0, 2.0));
        let qd = DVector::from_fn(3, |_, _| rng.uniform(-1.5, 1.5));
        let pose = reference::forward_kinematics(&chain, &q);
        let values: HashMap<String, f64> = names
            .iter()
            .zip(q.iter())
            .map(|(n, &v)| (n.to_string(), v))
            .collect();
        let tip = read_links(&text, "tool", &values).tip;
        assert!(
            (pose - tip).abs().max() < 1e-12,
            "state {state}: pose {pose} against {tip}"
        );
        let m = reference::mass_matrix(&chain, &q);
        let (kinetic, _) = energies(&text, "tool", &chain, &q, &qd);
        // The base and the links on it do not move; every other link counts.
        let from_m = 0.5 * qd.dot(&(&m * &qd));
        assert!(
            (from_m - kinetic).abs() < 1e-7 * kinetic.max(1.0),
            "state {state}: 1/2 qd' M qd = {from_m}, the links' kinetic energy {kinetic}"
        );
        let g = reference::gravity(&chain, &q);
        for i in 0..3 {
            let mut step = DVector::zeros(3);
            step[i] = 1e-6;
            let up = energies(&text, "tool", &chain, &(&q + &step), &qd).1;
            let down = energies(&text, "tool", &chain, &(&q - &step), &qd).1;
            let gradient = (up - down) / 2e-6;
            assert!(
                (g[i] - gradient).abs() < 1e-6 * gradient.abs().max(1.0),
                "state {state}: g[{i}] = {} against the potential's gradient {gradient}",
                g[i]
            );
        }
    }
}

fn message(file: &str, tip: Option<&str>) -> String {
    let options = Options {
        tip: tip.map(str::to_string),
        ..Options::default()
    };
    match generate_file(&workspace().join(file), file, &options) {
        Ok(_) => format!("{file}: accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn every_bad_urdf_is_rejected_with_its_message() {
    let folder = workspace().join("tests/bad_urdf");
    let mut files: Vec<String> = std::fs::read_dir(&folder)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|name| name.ends_with(".urdf") || name.ends_with(".yaml"))
        .collect();
    files.sort();
    assert!(
        files.len() >= 20,
        "expected the bad_urdf corpus, found {files:?}"
    );
    let messages: Vec<String> = files
        .iter()
        .map(|f| message(&format!("tests/bad_urdf/{f}"), Some("tip")))
        .collect();
    for m in &messages {
        assert!(!m.ends_with(": accepted"), "{m}");
        assert!(!m.contains('\n'), "one line: {m}");
        assert!(m.starts_with("tests/bad_urdf/"), "names the file: {m}");
    }
    insta::assert_snapshot!("bad_urdf_messages", messages.join("\n"));
}

/// CAD placeholders (the TIAGo's antenna inertia) load, with a warning each,
/// where they are negligible: fixed to the base, or merged into a moving
/// body that stays positive semi-definite to rounding. On a body they would
/// spoil, the same inertia is refused (`bad_urdf/indefinite_on_a_light_body.urdf`).
#[test]
fn indefinite_placeholder_inertias_load_where_they_are_negligible() {
    let file = "tests/urdf/cad_rounding.urdf";
    let loaded = load_chain(&workspace().join(file), file, Some("forearm")).unwrap();
    let warnings: Vec<String> = loaded.warnings.iter().map(ToString::to_string).collect();
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(
        warnings[0].starts_with("tests/urdf/cad_rounding.urdf:18:7: link `base_antenna_left_link`: inertial.inertia: is not positive semi-definite (eigenvalue -0.0000000353"),
        "{warnings:?}"
    );
    assert!(
        warnings[0].ends_with("accepted: it is fixed to the base and moves with no joint"),
        "{warnings:?}"
    );
    assert!(
        warnings[1].contains("link `forearm_antenna_link`")
            && warnings[1].ends_with("accepted: merged into the body of joint `elbow`, whose inertia is positive semi-definite to rounding"),
        "{warnings:?}"
    );
    // The antenna rides on the forearm: its milligram is in the body.
    let forearm = &loaded.chain.bodies[1];
    assert!(
        (forearm.inertia.mass - 1.000001).abs() < 1e-12,
        "{}",
        forearm.inertia.mass
    );
    let strict = Options {
        strict: true,
        tip: Some("forearm".into()),
    };
    assert!(
        generate_file(&workspace().join(file), file, &strict).is_err(),
        "strict refuses warnings"
    );
    let lenient = Options {
        tip: Some("forearm".into()),
        ..Options::default()
    };
    assert!(generate_file(&workspace().join(file), file, &lenient).is_ok());
}

#[test]
fn a_tip_that_is_not_a_link_lists_the_leaf_links() {
    let m = message("tests/urdf/tree.urdf", Some("hand"));
    assert_eq!(
        m,
        "tests/urdf/tree.urdf:10:1: tip link `hand` not found; the leaf links are `sensor`, `camera`, `left_finger`, `right_finger`"
    );
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 300, failure_persistence: None, ..Default::default() })]
    /// Mutated URDFs are accepted or rejected with one line naming the file; nothing panics.
    #[ignore = "slow tier: cargo test --workspace -- --ignored"]
    #[test]
    fn mutated_urdfs_never_panic(seed in proptest::prelude::any::<u64>(), which in 0usize..2) {
        let (file, tip) = [("robots/panda.urdf", "panda_link8"), ("tests/urdf/tree.urdf", "tool")][which];
        let text = std::fs::read_to_string(workspace().join(file)).unwrap();
        let mutated = mutate(&text, seed);
        let display = "mutated.urdf";
        match projdyn_codegen::parse::urdf::chain_from_urdf(&mutated, display, Some(tip)) {
            Ok(urdf) => match projdyn_codegen::generate_chain(urdf.chain) {
                Ok(generated) => proptest::prop_assert!(generated.source.contains("pub const DOF")),
                Err(e) => proptest::prop_assert!(!e.to_string().contains('\n'), "{}", e),
            },
            Err(e) => {
                let m = e.to_string();
                proptest::prop_assert!(m.starts_with(display) && !m.contains('\n'), "{}", m);
            }
        }
    }
}

/// URDF at scale: a chain of 100,000 fixed joints to one revolute joint
/// loads (the link and joint names are looked up, not searched: this took
/// 179 s), and 50,000 roots make a message of twenty names and a count.
#[test]
fn urdf_files_of_a_hundred_thousand_elements_load_in_linear_time() {
    let dir = workspace().join("target/urdf-scale");
    std::fs::create_dir_all(&dir).unwrap();
    let n = 100_000;
    let mut text = String::from("<robot name=\"long\">\n");
    for i in 0..=n {
        text.push_str(&format!("<link name=\"l{i}\"/>\n"));
    }
    text.push_str("<link name=\"tip\"><inertial><mass value=\"1\"/><origin xyz=\"0.1 0 0\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n");
    for i in 0..n {
        text.push_str(&format!(
            "<joint name=\"f{i}\" type=\"fixed\"><parent link=\"l{i}\"/><child link=\"l{}\"/><origin xyz=\"0.00001 0 0\"/></joint>\n",
            i + 1
        ));
    }
    text.push_str(&format!("<joint name=\"spin\" type=\"continuous\"><parent link=\"l{n}\"/><child link=\"tip\"/><axis xyz=\"0 0 1\"/></joint>\n</robot>\n"));
    let path = dir.join("long.urdf");
    std::fs::write(&path, &text).unwrap();
    let loaded = load_chain(&path, "long.urdf", Some("tip")).unwrap();
    assert_eq!(loaded.chain.dof(), 1);
    // 100,000 offsets of 10 um: the joint is 1 m out.
    let x = loaded.chain.bodies[0].placement.translation[0];
    assert!((x - 1.0).abs() < 1e-9, "{x}");

    let mut roots = String::from("<robot name=\"forest\">\n");
    for i in 0..50_000 {
        roots.push_str(&format!("<link name=\"r{i}\"/>\n"));
    }
    roots.push_str("</robot>\n");
    let path = dir.join("forest.urdf");
    std::fs::write(&path, &roots).unwrap();
    let message = load_chain(&path, "forest.urdf", None)
        .unwrap_err()
        .to_string();
    assert!(message.len() < 1000, "{} bytes", message.len());
    assert!(message.contains("`r19`, and 49980 more"), "{message}");
}

/// An axis is a direction whatever its scale: `0 0 1e300` and `0 0
/// 1e-300` are z (their squares overflow or vanish), and an absolute
/// `urdf:` path is shown as written, not glued to the robot file's folder.
#[test]
fn an_axis_of_any_scale_is_its_direction_and_absolute_paths_print_whole() {
    let dir = workspace().join("target/urdf-axis");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(workspace().join("tests/urdf/tree.urdf")).unwrap();
    let reference = load_chain(
        &workspace().join("tests/urdf/tree.urdf"),
        "tree.urdf",
        Some("tool"),
    )
    .unwrap();
    for scale in ["1e300", "1e-300"] {
        let s: f64 = scale.parse().unwrap();
        let scaled = text.replacen(
            "<axis xyz=\"0.3 0.4 0.8660254037844386\"/>",
            &format!(
                "<axis xyz=\"{:e} {:e} {:e}\"/>",
                0.3 * s,
                0.4 * s,
                0.866_025_403_784_438_6 * s
            ),
            1,
        );
        assert_ne!(scaled, text, "{scale}");
        let path = dir.join(format!("tree_{scale}.urdf"));
        std::fs::write(&path, scaled).unwrap();
        let loaded = load_chain(&path, "tree.urdf", Some("tool")).unwrap();
        let i = reference
            .chain
            .bodies
            .iter()
            .position(|b| b.axis != [0.0, 0.0, 1.0] && b.axis != [1.0, 0.0, 0.0])
            .unwrap();
        for (a, b) in loaded.chain.bodies[i]
            .axis
            .iter()
            .zip(reference.chain.bodies[i].axis)
        {
            assert!((a - b).abs() < 1e-15, "{scale}: {a} against {b}");
        }
    }
    let absolute = dir.join("absolute.yaml");
    std::fs::write(
        &absolute,
        "name: absolute\nurdf: /no/such/robot.urdf\ntip: tool\n",
    )
    .unwrap();
    let message = load_chain(&absolute, "robots/absolute.yaml", None)
        .unwrap_err()
        .to_string();
    assert!(message.contains("`/no/such/robot.urdf`"), "{message}");
    assert!(!message.contains("robots//no"), "{message}");
}

/// A URDF of `links` links whose shape comes from `seed`: each link hangs
/// from a random earlier one (a deep chain, a bush or anything between),
/// with every joint type, some names repeated, some parents missing, some
/// joints pointing back up (cycles), some inertials broken, and the
/// elements shuffled. Returns the text and a link to ask for as the tip.
fn random_large_urdf(seed: u64, links: usize) -> (String, String) {
    let mut rng = Rng::new(seed);
    fn pick(rng: &mut Rng, n: usize) -> usize {
        ((rng.unit() * n as f64) as usize).min(n.saturating_sub(1))
    }
    let chain_like = pick(&mut rng, 2) == 0;
    // Half the files have defects; in half of all, one joint in 2,000
    // moves, so that a tip's path has few enough joints to load.
    let defects = pick(&mut rng, 2) == 0;
    let moving_one_in = if pick(&mut rng, 2) == 0 { 2000 } else { 3 };
    let mut elements = Vec::with_capacity(2 * links);
    for i in 0..links {
        let inertial = if defects && pick(&mut rng, 3000) == 0 {
            ["", "<inertial><mass value=\"-1\"/></inertial>", "<inertial><mass value=\"1e300\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"][pick(&mut rng, 3)]
        } else {
            "<inertial><mass value=\"0.5\"/><origin xyz=\"0.01 0 0.02\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"
        };
        let name = if defects && pick(&mut rng, 2000) == 0 {
            pick(&mut rng, i + 1)
        } else {
            i
        };
        elements.push(format!("<link name=\"l{name}\">{inertial}</link>"));
        if i == 0 {
            continue;
        }
        let parent = if defects && pick(&mut rng, 1000) == 0 {
            // A parent that does not exist, or one below: a cycle or a second parent.
            [links + 7, i + pick(&mut rng, links - i)][pick(&mut rng, 2)]
        } else if chain_like {
            i - 1 - pick(&mut rng, 3).min(i - 1)
        } else {
            pick(&mut rng, i)
        };
        let kind = if defects && pick(&mut rng, 500) == 0 {
            ["floating", "planar", "bogus"][pick(&mut rng, 3)]
        } else if pick(&mut rng, moving_one_in) == 0 {
            ["revolute", "continuous", "prismatic"][pick(&mut rng, 3)]
        } else {
            "fixed"
        };
        let limit = if defects && pick(&mut rng, 200) == 0 {
            ""
        } else {
            "<limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"2\"/>"
        };
        let axis = if defects && pick(&mut rng, 500) == 0 {
            ["0 1e300 0", "0 0 0", "nan 0 1"][pick(&mut rng, 3)]
        } else {
            ["0 0 1", "1 0 0"][pick(&mut rng, 2)]
        };
        elements.push(format!(
            "<joint name=\"j{i}\" type=\"{kind}\"><parent link=\"l{parent}\"/><child link=\"l{i}\"/><origin xyz=\"0.001 0 0.002\" rpy=\"0 0.1 0\"/><axis xyz=\"{axis}\"/>{limit}</joint>"
        ));
    }
    for k in (1..elements.len()).rev() {
        let j = pick(&mut rng, k + 1);
        elements.swap(k, j);
    }
    let tip = format!("l{}", pick(&mut rng, links + 2));
    (
        format!(
            "<robot name=\"r{seed}\">\n{}\n</robot>\n",
            elements.join("\n")
        ),
        tip,
    )
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 24, failure_persistence: None, ..Default::default() })]
    /// URDF at scale: random trees and chains of 500 to 20,000 links (every
    /// joint type, repeated names, missing parents, cycles, broken
    /// inertials, shuffled) load or are refused with one line naming the
    /// file and at most 20 names; nothing panics, and each ends quickly
    /// (the parser is linear: the 100,000-element test above).
    #[test]
    fn random_large_urdfs_load_or_are_refused_in_one_line(seed in proptest::prelude::any::<u64>(), log_links in 2.7f64..4.3) {
        let links = 10f64.powf(log_links) as usize;
        let (text, tip) = random_large_urdf(seed, links);
        let display = "large.urdf";
        for tip in [None, Some(tip.as_str())] {
            match projdyn_codegen::parse::urdf::chain_from_urdf(&text, display, tip) {
                Ok(urdf) => {
                    proptest::prop_assert!(urdf.chain.dof() <= projdyn_codegen::chain::MAX_JOINTS);
                }
                Err(e) => {
                    let m = e.to_string();
                    proptest::prop_assert!(m.starts_with(display) && !m.contains('\n') && m.len() < 4000, "{}", m);
                }
            }
        }
    }
}
