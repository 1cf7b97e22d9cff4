//! The Cholesky factorisation of a symmetric positive definite 6 x 6 matrix and its
//! solves, written for the fixed size: nalgebra's `Cholesky` arithmetic, operation for
//! operation (the same figures, bit for bit: see the tests), without its generic views.
//! A grasp's normal equations (`J_oᵀ W J_o`) and the object's twist from its contacts
//! are factorised and solved every tick; nalgebra's generic column views made those
//! solves a tenth of the four-finger tick.

use nalgebra::{Matrix6, Vector6};

/// `A = L Lᵀ` of a symmetric positive definite `A` (its lower triangle read).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cholesky6 {
    l: Matrix6<f64>,
}

impl Cholesky6 {
    /// The factorisation of `a`, or None where a pivot is zero, negative or NaN (as
    /// `nalgebra::Matrix::cholesky`).
    #[inline]
    pub fn new(a: &Matrix6<f64>) -> Option<Self> {
        let mut m = *a;
        for j in 0..6 {
            for k in 0..j {
                // Column j from row j on, less L[j, k] times column k (nalgebra's axpy).
                let factor = m[(j, k)];
                for r in j..6 {
                    m[(r, j)] -= factor * m[(r, k)];
                }
            }
            let diag = m[(j, j)];
            // nalgebra's try_sqrt: a zero, negative or NaN pivot fails.
            if diag.is_nan() || diag <= 0.0 {
                return None;
            }
            let denom = diag.sqrt();
            m[(j, j)] = denom;
            for r in j + 1..6 {
                m[(r, j)] /= denom;
            }
        }
        Some(Self { l: m })
    }

    /// `x` with `A x = b`: `L y = b` forward, then `Lᵀ x = y` backward.
    #[inline]
    pub fn solve(&self, b: &Vector6<f64>) -> Vector6<f64> {
        let l = &self.l;
        let mut x = *b;
        for i in 0..6 {
            let coeff = x[i] / l[(i, i)];
            x[i] = coeff;
            for r in i + 1..6 {
                x[r] -= coeff * l[(r, i)];
            }
        }
        for i in (0..6).rev() {
            // nalgebra's dot product of the rows below: from zero, in order.
            let mut dot = 0.0;
            for k in i + 1..6 {
                dot += l[(k, i)] * x[k];
            }
            x[i] = (x[i] - dot) / l[(i, i)];
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (xorshift), values in [-1, 1).
    struct Draws(u64);
    impl Draws {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    #[test]
    fn factorisation_and_solve_are_nalgebras_bit_for_bit() {
        let mut d = Draws(0x9e37_79b9_7f4a_7c15);
        let (mut checked, mut refused) = (0, 0);
        for case in 0..4000 {
            let g = Matrix6::from_fn(|_, _| d.next());
            // Positive definite (G Gᵀ + a shift), and every fourth case indefinite.
            let shift = if case % 4 == 3 { -0.5 * d.next().abs() - 0.2 } else { 1e-3 * d.next().abs() };
            let mut a = g * g.transpose() + Matrix6::identity() * shift * (1.0 + 10.0 * d.next().abs());
            if case % 7 == 0 {
                // Scales far apart, as a grasp's forces and moments are.
                a[(3, 3)] *= 1e-4;
            }
            let b = Vector6::from_fn(|_, _| d.next() * 10.0);
            let ours = Cholesky6::new(&a);
            let theirs = a.cholesky();
            assert_eq!(ours.is_some(), theirs.is_some(), "case {case}: {a}");
            if let (Some(ours), Some(theirs)) = (ours, theirs) {
                let lower = |m: &Matrix6<f64>| Matrix6::from_fn(|r, c| if r >= c { m[(r, c)].to_bits() } else { 0 });
                assert_eq!(lower(&ours.l), lower(theirs.l_dirty()), "case {case}");
                let (x, y) = (ours.solve(&b), theirs.solve(&b));
                assert_eq!(x.map(f64::to_bits), y.map(f64::to_bits), "case {case}");
                checked += 1;
            } else {
                refused += 1;
            }
        }
        assert!(checked > 2500 && refused > 300, "{checked} factorised, {refused} refused");
        let mut nan = Matrix6::identity();
        nan[(2, 2)] = f64::NAN;
        assert!(Cholesky6::new(&nan).is_none() && nan.cholesky().is_none());
        assert!(Cholesky6::new(&Matrix6::zeros()).is_none());
    }
}
