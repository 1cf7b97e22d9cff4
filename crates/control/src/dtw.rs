//! Dynamic time warping with the symmetric1 step pattern, as "Nonprehensile Manipulation
//! for Rapid Object Spinning via Multisensory Learning from Demonstration" aligns its
//! demonstrations (eq. 8): `gamma(i, j) = h(i, j) + min(gamma(i-1, j-1), gamma(i-1, j),
//! gamma(i, j-1))` with `h` the Euclidean distance between two samples.
//!
//! It lives in the control crate because it prepares control profiles (the learned
//! spin's table) and is no part of any geometry; it runs once before a campaign, never
//! inside a control tick, so it allocates its cost matrix freely. Conventions follow
//! dtw-python's `symmetric1` (its test oracle): `gamma(0, 0) = h(0, 0)`, the distance is
//! `gamma(n-1, m-1)` (the paper writes `gamma(1, 1) = 0`, which only drops the first
//! term), and the backtrack prefers the diagonal, then `(i-1, j)`, then `(i, j-1)` on ties.

/// Why an alignment could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DtwError {
    /// A series holds no sample.
    #[error("{name} must hold at least one sample, got 0")]
    Empty { name: &'static str },
    /// A series' flat length is not a multiple of its width, or the width is 0.
    #[error("{name} has {len} values, not a whole number of samples of width {width}")]
    Shape { name: &'static str, len: usize, width: usize },
    /// A sample is NaN or infinite.
    #[error("{name}[{index}] must be finite, got {value}")]
    NonFinite { name: &'static str, index: usize, value: f64 },
    /// Finite samples so far apart that their distance (or the cumulative cost) overflows.
    #[error("the cost of aligning a[{i}] with b[{j}] overflows to {value}: the samples are too large")]
    Overflow { i: usize, j: usize, value: f64 },
    /// The cost matrix would be too large.
    #[error("{name}: {n} x {m} samples exceed the {max} cells an alignment may use")]
    TooLarge { name: &'static str, n: usize, m: usize, max: usize },
}

/// At most this many cells of the cost matrix (8 bytes each: 1.6 GB).
pub const MAX_DTW_CELLS: usize = 200_000_000;

/// The optimal alignment of two series.
#[derive(Debug, Clone, PartialEq)]
pub struct Alignment {
    /// The cumulative distance `gamma(n-1, m-1)`.
    pub distance: f64,
    /// The warping path from `(0, 0)` to `(n-1, m-1)`: pairs (index in `a`, index in `b`).
    pub path: Vec<(usize, usize)>,
}

fn check(name: &'static str, values: &[f64], width: usize) -> Result<usize, DtwError> {
    if width == 0 || values.len() % width != 0 {
        return Err(DtwError::Shape { name, len: values.len(), width });
    }
    if values.is_empty() {
        return Err(DtwError::Empty { name });
    }
    if let Some((index, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(DtwError::NonFinite { name, index: index / width, value });
    }
    Ok(values.len() / width)
}

/// Aligns `a` and `b`, row-major series of samples `width` wide (`a.len() / width`
/// and `b.len() / width` samples).
pub fn dtw_symmetric1(a: &[f64], b: &[f64], width: usize) -> Result<Alignment, DtwError> {
    let n = check("a", a, width)?;
    let m = check("b", b, width)?;
    if n.checked_mul(m).is_none_or(|cells| cells > MAX_DTW_CELLS) {
        return Err(DtwError::TooLarge { name: "a x b", n, m, max: MAX_DTW_CELLS });
    }
    let h = |i: usize, j: usize| -> f64 {
        let (x, y) = (&a[i * width..(i + 1) * width], &b[j * width..(j + 1) * width]);
        x.iter().zip(y).map(|(p, q)| (p - q) * (p - q)).sum::<f64>().sqrt()
    };
    let mut gamma = vec![f64::INFINITY; n * m];
    for i in 0..n {
        for j in 0..m {
            let best = if i == 0 && j == 0 {
                0.0
            } else {
                let diag = if i > 0 && j > 0 { gamma[(i - 1) * m + j - 1] } else { f64::INFINITY };
                let up = if i > 0 { gamma[(i - 1) * m + j] } else { f64::INFINITY };
                let left = if j > 0 { gamma[i * m + j - 1] } else { f64::INFINITY };
                diag.min(up).min(left)
            };
            let cost = h(i, j) + best;
            if !cost.is_finite() {
                return Err(DtwError::Overflow { i, j, value: cost });
            }
            gamma[i * m + j] = cost;
        }
    }
    let mut path = vec![(n - 1, m - 1)];
    let (mut i, mut j) = (n - 1, m - 1);
    // Every cost is finite here, so a step off the matrix (an infinite sentinel) is
    // never taken; the edges are still handled apart.
    while i > 0 || j > 0 {
        (i, j) = if i == 0 {
            (0, j - 1)
        } else if j == 0 {
            (i - 1, 0)
        } else {
            let (diag, up, left) = (gamma[(i - 1) * m + j - 1], gamma[(i - 1) * m + j], gamma[i * m + j - 1]);
            if diag <= up && diag <= left {
                (i - 1, j - 1)
            } else if up <= left {
                (i - 1, j)
            } else {
                (i, j - 1)
            }
        };
        path.push((i, j));
    }
    path.reverse();
    Ok(Alignment { distance: gamma[n * m - 1], path })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_series_align_on_the_diagonal_at_zero_cost() {
        let a = [0.0, 1.0, 2.0, 3.0];
        let out = dtw_symmetric1(&a, &a, 1).unwrap();
        assert_eq!(out.distance, 0.0);
        assert_eq!(out.path, vec![(0, 0), (1, 1), (2, 2), (3, 3)]);
    }

    #[test]
    fn a_repeated_sample_is_absorbed_by_a_horizontal_step() {
        // b repeats a's second sample: the warp matches both copies to it at no cost.
        let out = dtw_symmetric1(&[0.0, 1.0, 2.0], &[0.0, 1.0, 1.0, 2.0], 1).unwrap();
        assert_eq!(out.distance, 0.0);
        assert_eq!(out.path, vec![(0, 0), (1, 1), (1, 2), (2, 3)]);
    }

    #[test]
    fn overflowing_distances_are_refused_not_infinite() {
        // Found by the fuzz suite: 1e300 apart made an infinite distance, and the
        // backtrack through infinite costs stepped off the matrix.
        assert!(matches!(dtw_symmetric1(&[0.0], &[1e300], 1), Err(DtwError::Overflow { i: 0, j: 0, .. })));
        assert!(matches!(dtw_symmetric1(&[0.0], &[1e300, 0.0], 1), Err(DtwError::Overflow { .. })));
    }

    #[test]
    fn bad_series_are_refused_by_name() {
        assert!(matches!(dtw_symmetric1(&[], &[1.0], 1), Err(DtwError::Empty { name: "a" })));
        assert!(matches!(dtw_symmetric1(&[1.0, 2.0, 3.0], &[1.0, 2.0], 2), Err(DtwError::Shape { name: "a", .. })));
        assert!(matches!(
            dtw_symmetric1(&[1.0], &[1.0, f64::NAN], 1),
            Err(DtwError::NonFinite { name: "b", index: 1, .. })
        ));
    }
}
