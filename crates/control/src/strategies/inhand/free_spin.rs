//! The released cube's spin on the table: Coulomb friction decelerates it at a constant
//! rate until it stops (the free-rotation model of the state estimator and of its catch).

/// Standard gravity (m/s^2).
const GRAVITY: f64 = 9.806_65;

/// A spin under constant friction deceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeSpin {
    /// Deceleration (rad/s^2, >= 0) while the cube turns.
    pub deceleration: f64,
}

impl FreeSpin {
    /// Friction `coefficient` (deceleration `coefficient * g / object_size`) for a cube of
    /// side `object_size` (m): Coulomb friction's torque over a cube's inertia scales so.
    pub fn new(coefficient: f64, object_size: f64) -> Self {
        Self { deceleration: coefficient * GRAVITY / object_size }
    }

    /// The rate after `dt` seconds from `omega`: slowed toward 0, never past it.
    pub fn rate_after(&self, omega: f64, dt: f64) -> f64 {
        let slowed = omega.abs() - self.deceleration * dt;
        if slowed <= 0.0 { 0.0 } else { slowed.copysign(omega) }
    }

    /// The angle turned in `dt` seconds from rate `omega` (stopping when the rate reaches 0).
    pub fn angle_after(&self, omega: f64, dt: f64) -> f64 {
        let speed = omega.abs();
        let moving = if self.deceleration > 0.0 { dt.min(speed / self.deceleration) } else { dt };
        (speed * moving - 0.5 * self.deceleration * moving * moving).copysign(omega)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_spin_slows_by_the_closed_form_and_stops_at_rest() {
        let spin = FreeSpin { deceleration: 40.0 };
        // 10 rad/s stops after 0.25 s, having turned 10^2 / (2 * 40) = 1.25 rad.
        assert!((spin.angle_after(10.0, 0.1) - (1.0 - 0.2)).abs() < 1e-12);
        assert!((spin.angle_after(10.0, 1.0) - 1.25).abs() < 1e-12);
        assert!((spin.angle_after(-10.0, 1.0) + 1.25).abs() < 1e-12);
        assert_eq!(spin.rate_after(10.0, 1.0), 0.0);
        assert!((spin.rate_after(-10.0, 0.1) + 6.0).abs() < 1e-12);
        let frictionless = FreeSpin { deceleration: 0.0 };
        assert_eq!(frictionless.angle_after(3.0, 2.0), 6.0);
    }
}
