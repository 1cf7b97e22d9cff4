//! The parameters of one four-finger grasp, lift or regrasp ("Regrasping Control by
//! Multi-fingered Robot Hand", sections 4-5), as plain data.
//!
//! [`FourFingerConfig::default`] holds the paper's values where it gives them (the PID
//! gains K_P = 1500, K_D = 30, K_I = 20 at 2 ms, h_g = 1.5 N, the PVC pipe: 218.2 g,
//! diameter 70 mm, mu = 0.686, the regrasp from fingers {1, 2, 4} to {1, 2, 3} with the
//! switch at 7 s or the shift over 6-8 s) and this project's choices elsewhere (the
//! grasp-force gain K_F, the joint servo of the thumb's opposition joint and of idle
//! fingers, the velocity filter). Fingers are numbered 0-3 here (the paper's 1-4:
//! thumb, index, middle, ring). SI units, radians, seconds from the reset.

use super::error::{FourFingerError, Result, check};

/// How the grasp passes from the initial fingers to the final ones.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "lowercase"))]
pub enum RegraspMode {
    /// No regrasp: the initial fingers hold (the lift).
    Hold,
    /// Switch every grasping parameter at `switch_time` (the paper's baseline).
    Instantaneous,
    /// Shift the grasping parameters linearly over `[t0, tf]` (eqs. 20-21).
    Smooth,
}

/// Deserialized, every missing field takes [`FourFingerConfig::default`]'s value.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(default, deny_unknown_fields))]
pub struct FourFingerConfig {
    // --- object model (what the controller believes) -----------------------------
    /// Mass (kg) and principal moments of inertia about its centre, object frame (kg m²).
    pub object_mass: f64,
    pub object_inertia: [f64; 3],
    /// Cylinder radius (m) and axis in the object frame (unit).
    pub object_radius: f64,
    pub object_axis: [f64; 3],
    /// Where the object sits at the reset: world position (m) and orientation
    /// (w, x, y, z) of its frame (the grasp plan; the controller measures from there).
    pub object_position: [f64; 3],
    pub object_quat: [f64; 4],
    /// Static friction coefficient finger-object.
    pub friction: f64,
    /// Fingertip hemisphere radius (m): contacts lie this far inside the tip centres.
    pub tip_radius: f64,
    /// Gravity, world frame (m/s²).
    pub gravity: [f64; 3],
    /// Mass (kg) below each fingertip's F/T sensor (the tip body). The sensor reads the
    /// tip's push on the object less the tip's weight; the controller adds the weight
    /// back with the tip's orientation from its own kinematics (an F/T driver's
    /// tool-weight compensation). 0 for a sensor that reads the push itself.
    pub tip_mass: f64,
    // --- laws --------------------------------------------------------------------
    /// Object-pose PID (eq. 17): 1/s², 1/s³, 1/s.
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    /// Grasp-force integral gain K_F (eq. 19), 1/s.
    pub kf: f64,
    /// h_g (N): the reference grasping parameter of every thumb-finger pair (the
    /// finger-finger pair of a grasp carries none).
    pub grasp_force: f64,
    /// Joint servo (N m/rad, N m s/rad) of the thumb's opposition joint (the redundant
    /// thumb's rule: held at its grasp angle) and of fingers out of the grasp.
    pub joint_kp: f64,
    pub joint_kd: f64,
    /// Motor torque limit at the joint (N m).
    pub torque_limit: f64,
    /// Low-pass time constant of the velocity estimates (s).
    pub velocity_time_constant: f64,
    /// The joining finger's approach in the smooth shift: over `approach_time` (s)
    /// before t0 it is pushed toward the pipe along
    /// the contact normal by a force ramping up to `approach_force` (N) at t0, its
    /// joints damped by `approach_damping` (N m s/rad), so that it touches slowly
    /// (a few mm/s) before it takes any load; the push then fades out as the final
    /// grasp's share grows. It keeps the joining finger's normal force above the
    /// tangential force its joints' dry friction leaves at a finger at rest (about
    /// 0.1 N), so that it stays inside its friction cone while its share is small.
    pub approach_time: f64,
    pub approach_force: f64,
    pub approach_damping: f64,
    /// Whether the instantaneous switch's joining finger makes the same approach, over
    /// `approach_time` before the switch, so that it touches the pipe before it takes
    /// the grasp (the paper's baseline passes through the four-finger grasp, and both
    /// modes then start their transition from the same contact). `false`: it waits off
    /// the pipe until the switch and strikes it then.
    pub instantaneous_approach: bool,
    /// A finger counts in the object's motion estimate (eq. 9) only while its F/T
    /// sensor reads at least this push along the contact normal (N): a finger that does
    /// not touch does not move with the object.
    pub contact_force_threshold: f64,

    // --- task --------------------------------------------------------------------
    /// The fingers (0 thumb, 1 index, 2 middle, 3 ring) of the grasp before and after.
    pub initial_fingers: [usize; 3],
    pub final_fingers: [usize; 3],
    pub mode: RegraspMode,
    /// Shift start and end (s, eqs. 20-21) and the instantaneous switch (s).
    pub t0: f64,
    pub tf: f64,
    pub switch_time: f64,
    /// Lift of the object reference: `lift_height` (m) along `lift_direction` (world,
    /// unit) by a minimum-jerk profile from `lift_start` (s) over `lift_duration` (s).
    pub lift_height: f64,
    pub lift_direction: [f64; 3],
    pub lift_start: f64,
    pub lift_duration: f64,
}

impl Default for FourFingerConfig {
    fn default() -> Self {
        let (m, r, l) = (0.2182, 0.035, 0.135);
        // A PVC tube (1400 kg/m³) of this mass and size has a 5.7 mm wall:
        // I_axis = m (r_o² + r_i²) / 2, I_across = m (3 (r_o² + r_i²) + L²) / 12.
        let ri: f64 = r - 0.0057;
        let ia = 0.5 * m * (r * r + ri * ri);
        let it = m * (3.0 * (r * r + ri * ri) + l * l) / 12.0;
        Self {
            object_mass: m,
            object_inertia: [it, it, ia],
            object_radius: r,
            object_axis: [0.0, 0.0, 1.0],
            object_position: [0.0, 0.0, 0.0],
            object_quat: [1.0, 0.0, 0.0, 0.0],
            friction: 0.686,
            tip_radius: 0.01,
            gravity: [0.0, 0.0, -9.81],
            tip_mass: 0.0,
            kp: 1500.0,
            ki: 20.0,
            kd: 30.0,
            kf: 5.0,
            grasp_force: 1.5,
            joint_kp: 2.0,
            joint_kd: 0.05,
            torque_limit: 0.75,
            velocity_time_constant: 0.004,
            approach_time: 0.5,
            approach_force: 0.5,
            approach_damping: 0.3,
            instantaneous_approach: true,
            contact_force_threshold: 0.1,
            initial_fingers: [0, 1, 3],
            final_fingers: [0, 1, 2],
            mode: RegraspMode::Smooth,
            t0: 6.0,
            tf: 8.0,
            switch_time: 7.0,
            lift_height: 0.0,
            lift_direction: [0.0, 0.0, 1.0],
            lift_start: 1.0,
            lift_duration: 2.0,
        }
    }
}

fn finger_set(name: &'static str, s: [usize; 3]) -> Result<()> {
    let bad = |why| FourFingerError::BadFingerSet { name, a: s[0] + 1, b: s[1] + 1, c: s[2] + 1, why };
    if s.iter().any(|&f| f > 3) {
        return Err(FourFingerError::BadFingerSet { name, a: s[0], b: s[1], c: s[2], why: "must name fingers 0-3" });
    }
    if s[0] == s[1] || s[0] == s[2] || s[1] == s[2] {
        return Err(bad("must be three distinct fingers"));
    }
    if s[0] != 0 {
        return Err(bad("must start with the thumb (finger 1): only the thumb opposes the others"));
    }
    Ok(())
}

impl FourFingerConfig {
    /// The config if every value is in range, else an error naming the first that is not.
    pub fn validated(self) -> Result<Self> {
        let c = self;
        check("object.mass", c.object_mass, c.object_mass > 0.0, "finite and > 0 (kg)")?;
        for v in c.object_inertia {
            check("object_inertia", v, v > 0.0, "finite and > 0 (kg m^2)")?;
        }
        check("object.diameter / 2", c.object_radius, c.object_radius > 0.0, "finite and > 0 (m)")?;
        let axis = c.object_axis.iter().map(|v| v * v).sum::<f64>().sqrt();
        check("|object_axis|", axis, (axis - 1.0).abs() < 1e-6, "1")?;
        for v in c.object_position.iter().chain(c.gravity.iter()) {
            check("object_position / gravity", *v, true, "finite")?;
        }
        let q = c.object_quat.iter().map(|v| v * v).sum::<f64>().sqrt();
        check("|object_quat|", q, (q - 1.0).abs() < 1e-6, "1")?;
        check("object.friction", c.friction, c.friction > 0.0, "finite and > 0")?;
        check("tip_radius", c.tip_radius, c.tip_radius >= 0.0, "finite and >= 0 (m)")?;
        check("tip_mass", c.tip_mass, c.tip_mass >= 0.0, "finite and >= 0 (kg)")?;
        check("kp", c.kp, c.kp >= 0.0, "finite and >= 0")?;
        check("ki", c.ki, c.ki >= 0.0, "finite and >= 0")?;
        check("kd", c.kd, c.kd >= 0.0, "finite and >= 0")?;
        check("kf", c.kf, c.kf >= 0.0, "finite and >= 0")?;
        check("regrasp.grasp_force", c.grasp_force, c.grasp_force >= 0.0, "finite and >= 0 (N)")?;
        check("joint_kp", c.joint_kp, c.joint_kp >= 0.0, "finite and >= 0")?;
        check("joint_kd", c.joint_kd, c.joint_kd >= 0.0, "finite and >= 0")?;
        check("torque_limit", c.torque_limit, c.torque_limit > 0.0, "finite and > 0 (N m)")?;
        check("velocity_time_constant", c.velocity_time_constant, c.velocity_time_constant >= 0.0, ">= 0 (s)")?;
        check("approach_time", c.approach_time, c.approach_time >= 0.0, "finite and >= 0 (s)")?;
        check("approach_force", c.approach_force, c.approach_force >= 0.0, "finite and >= 0 (N)")?;
        check("approach_damping", c.approach_damping, c.approach_damping >= 0.0, "finite and >= 0 (N m s/rad)")?;
        check(
            "contact_force_threshold",
            c.contact_force_threshold,
            c.contact_force_threshold >= 0.0,
            "finite and >= 0 (N)",
        )?;
        finger_set("initial_fingers", c.initial_fingers)?;
        finger_set("final_fingers", c.final_fingers)?;
        check("regrasp.t0", c.t0, c.t0 >= 0.0, "finite and >= 0 (s)")?;
        check("regrasp.tf", c.tf, true, "finite (s)")?;
        if c.tf <= c.t0 {
            return Err(FourFingerError::ShiftNotIncreasing { t0: c.t0, tf: c.tf });
        }
        check("switch_time", c.switch_time, c.switch_time >= 0.0, "finite and >= 0 (s)")?;
        if c.mode != RegraspMode::Hold {
            let shared = c.final_fingers.iter().filter(|f| c.initial_fingers.contains(f)).count();
            if shared != 2 {
                let s = c.final_fingers;
                return Err(FourFingerError::BadFingerSet {
                    name: "final_fingers",
                    a: s[0] + 1,
                    b: s[1] + 1,
                    c: s[2] + 1,
                    why: "must share exactly two fingers with initial_fingers (one finger hands over)",
                });
            }
        }
        check("lift_height", c.lift_height, true, "finite (m)")?;
        let d = c.lift_direction.iter().map(|v| v * v).sum::<f64>().sqrt();
        check("|lift_direction|", d, (d - 1.0).abs() < 1e-6, "1")?;
        check("lift_start", c.lift_start, c.lift_start >= 0.0, "finite and >= 0 (s)")?;
        check("lift_duration", c.lift_duration, c.lift_duration > 0.0, "finite and > 0 (s)")?;
        Ok(c)
    }
}
