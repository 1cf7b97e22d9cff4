//! Rate of a sampled signal by least squares over its last N samples (fixed capacity).

/// Slope of the best line through the last `N` (time, value) samples.
#[derive(Debug, Clone, Copy)]
pub struct RateEstimator<const N: usize> {
    t: [f64; N],
    v: [f64; N],
    len: usize,
    head: usize,
}

impl<const N: usize> Default for RateEstimator<N> {
    fn default() -> Self {
        Self { t: [0.0; N], v: [0.0; N], len: 0, head: 0 }
    }
}

impl<const N: usize> RateEstimator<N> {
    pub fn clear(&mut self) {
        self.len = 0;
        self.head = 0;
    }

    pub fn push(&mut self, t: f64, value: f64) {
        self.t[self.head] = t;
        self.v[self.head] = value;
        self.head = (self.head + 1) % N;
        self.len = (self.len + 1).min(N);
    }

    /// The least-squares slope, once at least two samples at distinct times are held.
    pub fn rate(&self) -> Option<f64> {
        if self.len < 2 {
            return None;
        }
        let n = self.len as f64;
        let (mut st, mut sv) = (0.0, 0.0);
        for i in 0..self.len {
            st += self.t[i];
            sv += self.v[i];
        }
        let (mt, mv) = (st / n, sv / n);
        let (mut stt, mut stv) = (0.0, 0.0);
        for i in 0..self.len {
            let dt = self.t[i] - mt;
            stt += dt * dt;
            stv += dt * (self.v[i] - mv);
        }
        (stt > 0.0).then(|| stv / stt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_of_a_line_is_exact_and_old_samples_drop_out() {
        let mut r = RateEstimator::<4>::default();
        assert_eq!(r.rate(), None);
        for k in 0..10 {
            let t = k as f64 * 1e-3;
            // A kink at k = 5: only the last four samples (slope 3) count at the end.
            let v = if k < 5 { 7.0 * t } else { 7.0 * 4e-3 + 3.0 * (t - 4e-3) };
            r.push(t, v);
        }
        assert!((r.rate().unwrap() - 3.0).abs() < 1e-9);
        r.clear();
        r.push(1.0, 2.0);
        r.push(1.0, 3.0);
        assert_eq!(r.rate(), None);
    }
}
