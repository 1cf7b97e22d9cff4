//! The ViperX 300 6-DoF arm for the Rust benches, built from the figures of the plant's
//! MJCF (`python/regrasp/plants/vx300s.xml`): the same body frames, inertial frames,
//! masses, inertias, joint axes and joint parameters, base_link to the pinch site.

use regrasp_kinematics::serial_chain::{MjcfBody, MjcfJoint, MjcfJointType, MjcfSite, MjcfTree, SerialChain};

/// One body's figures: name, parent, position in the parent, inertial frame (position,
/// orientation w x y z), mass and principal inertia.
type BodyRow = (&'static str, usize, [f64; 3], [f64; 3], [f64; 4], f64, [f64; 3]);

/// The bodies, each after its parent.
const BODIES: [BodyRow; 11] = [
    ("world", 0, [0.0; 3], [0.0; 3], [1.0, 0.0, 0.0, 0.0], 0.0, [0.0; 3]),
    (
        "base_link",
        0,
        [0.0; 3],
        [-0.0534774, -0.000562575, 0.0205961],
        [-0.00292324, 0.712517, 0.00480387, 0.701633],
        0.969034,
        [0.0071633, 0.00602451, 0.00169819],
    ),
    (
        "shoulder_link",
        1,
        [0.0, 0.0, 0.079],
        [0.000259233, -3.3552e-06, 0.0116129],
        [-0.476119, 0.476083, 0.52279, 0.522826],
        0.798614,
        [0.00120156, 0.00113744, 0.0009388],
    ),
    (
        "upper_arm_link",
        2,
        [0.0, 0.0, 0.04805],
        [0.0206949, 4e-10, 0.226459],
        [0.0, 0.0728458, 0.0, 0.997343],
        0.792592,
        [0.00911338, 0.008925, 0.000759317],
    ),
    (
        "upper_forearm_link",
        3,
        [0.05955, 0.0, 0.3],
        [0.105723, 0.0, 0.0],
        [-0.000621631, 0.704724, 0.0105292, 0.709403],
        0.322228,
        [0.00144107, 0.00134228, 0.000152047],
    ),
    (
        "lower_forearm_link",
        4,
        [0.2, 0.0, 0.0],
        [0.0513477, 0.00680462, 0.0],
        [-0.702604, -0.0796724, -0.702604, 0.0796724],
        0.414823,
        [0.0005911, 0.000546493, 0.000155707],
    ),
    (
        "wrist_link",
        5,
        [0.1, 0.0, 0.0],
        [0.046743, -7.6652e-06, 0.010565],
        [-0.00100191, 0.544586, 0.0026583, 0.8387],
        0.115395,
        [5.45707e-05, 4.63101e-05, 4.32692e-05],
    ),
    (
        "gripper_link",
        6,
        [0.069744, 0.0, 0.0],
        [0.0395662, -2.56311e-07, 0.00400649],
        [0.62033, 0.619916, -0.339682, 0.339869],
        0.251652,
        [0.000689546, 0.000650316, 0.000468142],
    ),
    (
        "gripper_prop_link",
        7,
        [0.0485, 0.0, 0.0],
        [0.002378, 2.85e-08, 0.0],
        [0.0, 0.0, 0.897698, 0.440611],
        0.008009,
        [4.2979e-06, 2.8868e-06, 1.5314e-06],
    ),
    (
        "left_finger_link",
        7,
        [0.0687, 0.0, 0.0],
        [0.017344, -0.0060692, 0.0],
        [0.449364, 0.449364, -0.54596, -0.54596],
        0.034796,
        [2.48003e-05, 1.417e-05, 1.20797e-05],
    ),
    (
        "right_finger_link",
        7,
        [0.0687, 0.0, 0.0],
        [0.017344, 0.0060692, 0.0],
        [0.44937, -0.44937, 0.545955, -0.545955],
        0.034796,
        [2.48002e-05, 1.417e-05, 1.20798e-05],
    ),
];

fn body(&(name, parent, pos, ipos, iquat, mass, inertia): &BodyRow) -> MjcfBody {
    MjcfBody { name: name.into(), parent, pos, quat: [1.0, 0.0, 0.0, 0.0], ipos, iquat, mass, inertia }
}

fn joint(name: &str, kind: MjcfJointType, body: usize, axis: [f64; 3], losses: [f64; 3]) -> MjcfJoint {
    MjcfJoint {
        name: name.into(),
        kind,
        body,
        pos: [0.0; 3],
        axis,
        qpos0: 0.0,
        hold: 0.0,
        range: None,
        armature: losses[0],
        damping: losses[1],
        frictionloss: losses[2],
    }
}

/// The arm's chain (6 revolute joints).
pub fn chain() -> SerialChain {
    let y = [0.0, 1.0, 0.0];
    let x = [1.0, 0.0, 0.0];
    let bodies = BODIES.iter().map(body).collect();
    let joints = vec![
        joint("waist", MjcfJointType::Hinge, 2, [0.0, 0.0, 1.0], [0.0, 2.86, 0.0]),
        joint("shoulder", MjcfJointType::Hinge, 3, y, [0.004, 6.25, 0.06]),
        joint("elbow", MjcfJointType::Hinge, 4, y, [0.072, 8.15, 1.74]),
        joint("forearm_roll", MjcfJointType::Hinge, 5, x, [0.060, 3.07, 0.0]),
        joint("wrist_angle", MjcfJointType::Hinge, 6, y, [0.0, 1.18, 0.0]),
        joint("wrist_rotate", MjcfJointType::Hinge, 7, x, [0.0, 0.78, 0.0]),
        joint("left_finger", MjcfJointType::Slide, 9, y, [0.251, 10.0, 0.0]),
        joint("right_finger", MjcfJointType::Slide, 10, y, [0.251, 10.0, 0.0]),
    ];
    let sites = vec![MjcfSite { name: "pinch".into(), body: 7, pos: [0.1, 0.0, 0.0], quat: [1.0, 0.0, 0.0, 0.0] }];
    let tree = MjcfTree { bodies, joints, sites, gravity: [0.0, 0.0, -9.81] };
    tree.serial_chain("base_link", "pinch").expect("the ViperX tree is valid").chain
}
