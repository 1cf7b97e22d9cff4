//! The in-hand regrasping paper's high-speed camera as a model, the pose camera of the
//! Python layer (`regrasp.sensors.pose_camera`, mode "model"): a frame exposed at `t`
//! gives the cube's centroid with Gaussian noise of `centroid_noise_px` pixels and its
//! orientation with noise `edge_noise_px * pixel_size / (size / 2)`, modulo 90 deg in
//! (-45, 45] deg, visible `latency_ns` after exposure (an rtloop [`DelayLine`]).

use core::f64::consts::FRAC_PI_2;

use regrasp_control::strategies::inhand::ObjectEstimate;
use regrasp_rtloop::DelayLine;

use crate::error::{Result, SimError, non_negative, positive};
use crate::normal_deviates::NormalDeviates;

/// The camera's figures (the in-hand experiment's `CameraSpec` defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraParameters {
    /// Frame rate (Hz): 700.
    pub fps: u64,
    /// Exposure to visibility (ns): 1 000 000.
    pub latency_ns: u64,
    /// Metres per pixel on the table: 0.25e-3.
    pub pixel_size: f64,
    /// Centroid noise (pixels, standard deviation): 0.3.
    pub centroid_noise_px: f64,
    /// Outline noise (pixels, standard deviation): 0.5.
    pub edge_noise_px: f64,
}

impl Default for CameraParameters {
    fn default() -> Self {
        Self { fps: 700, latency_ns: 1_000_000, pixel_size: 0.25e-3, centroid_noise_px: 0.3, edge_noise_px: 0.5 }
    }
}

/// `angle` modulo 90 deg, in (-45, 45] deg (radians in and out).
pub fn wrap_quarter(angle: f64) -> f64 {
    -((-angle + FRAC_PI_2 / 2.0).rem_euclid(FRAC_PI_2) - FRAC_PI_2 / 2.0)
}

/// The camera: exposes frames, keeps them until visible.
#[derive(Debug, Clone)]
pub struct PlanarCamera {
    parameters: CameraParameters,
    centroid_sigma: f64,
    angle_sigma: f64,
    noise: NormalDeviates,
    line: DelayLine,
}

impl PlanarCamera {
    /// A camera on a cube of side `object_size` (m), its noise drawn from `seed`.
    pub fn new(parameters: CameraParameters, object_size: f64, seed: u64) -> Result<Self> {
        if parameters.fps == 0 {
            return Err(SimError::InvalidParameter { name: "camera.fps", value: 0.0, requirement: "> 0 Hz" });
        }
        positive("camera.pixel_size", parameters.pixel_size)?;
        non_negative("camera.centroid_noise_px", parameters.centroid_noise_px)?;
        non_negative("camera.edge_noise_px", parameters.edge_noise_px)?;
        positive("object_size", object_size)?;
        let capacity = 4 + (parameters.latency_ns * parameters.fps / 1_000_000_000) as usize;
        let line = DelayLine::new(parameters.latency_ns, 3, capacity).map_err(|_| SimError::InvalidParameter {
            name: "camera.latency_ns",
            value: parameters.latency_ns as f64,
            requirement: "a delay line of it",
        })?;
        Ok(Self {
            centroid_sigma: parameters.centroid_noise_px * parameters.pixel_size,
            angle_sigma: parameters.edge_noise_px * parameters.pixel_size / (0.5 * object_size),
            parameters,
            noise: NormalDeviates::new(seed),
            line,
        })
    }

    pub fn parameters(&self) -> &CameraParameters {
        &self.parameters
    }

    /// A frame exposed at `t_ns` of the cube at (x, y, yaw): three deviates per frame.
    pub fn expose(&mut self, t_ns: u64, x: f64, y: f64, yaw: f64) {
        let estimate = [
            x + self.centroid_sigma * self.noise.standard_normal(),
            y + self.centroid_sigma * self.noise.standard_normal(),
            wrap_quarter(yaw + self.angle_sigma * self.noise.standard_normal()),
        ];
        // Frames come in time order, so the push only fails on a non-increasing time,
        // which the loop's schedule rules out; such a frame would be dropped.
        let _ = self.line.push(t_ns, &estimate);
    }

    /// The newest estimate visible at `t_ns`, if any.
    pub fn latest(&self, t_ns: u64) -> Option<ObjectEstimate> {
        match self.line.latest(t_ns) {
            Ok(Some(s)) => Some(ObjectEstimate {
                t_ns: s.t_sample_ns.min(i64::MAX as u64) as i64,
                x: s.values[0],
                y: s.values[1],
                theta: s.values[2],
            }),
            _ => None,
        }
    }
}
