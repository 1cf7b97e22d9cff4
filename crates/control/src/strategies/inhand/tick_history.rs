//! A fixed-size ring buffer of the estimator's last ticks (oldest dropped first), so that a
//! late camera frame can be fused at its exposure and the ticks since replayed.

/// The last `N` entries pushed, oldest first by index.
#[derive(Debug, Clone, Copy)]
pub struct TickHistory<T: Copy, const N: usize> {
    entries: [T; N],
    /// Index in `entries` of the oldest entry.
    start: usize,
    len: usize,
}

impl<T: Copy, const N: usize> TickHistory<T, N> {
    /// An empty history; `fill` only initialises the storage.
    pub fn new(fill: T) -> Self {
        Self { entries: [fill; N], start: 0, len: 0 }
    }

    pub fn clear(&mut self) {
        self.start = 0;
        self.len = 0;
    }

    pub fn len(&self) -> usize {
        self.len
    }

    /// Appends `entry`, dropping the oldest when full.
    pub fn push(&mut self, entry: T) {
        if self.len < N {
            self.entries[(self.start + self.len) % N] = entry;
            self.len += 1;
        } else {
            self.entries[self.start] = entry;
            self.start = (self.start + 1) % N;
        }
    }

    /// The `i`-th oldest entry (0: the oldest), if held.
    pub fn get(&self, i: usize) -> Option<&T> {
        (i < self.len).then(|| &self.entries[(self.start + i) % N])
    }

    pub fn get_mut(&mut self, i: usize) -> Option<&mut T> {
        (i < self.len).then(|| &mut self.entries[(self.start + i) % N])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_the_newest_n_in_order() {
        let mut h = TickHistory::<i32, 3>::new(0);
        assert_eq!((h.len(), h.get(0)), (0, None));
        for k in 1..=5 {
            h.push(k);
        }
        assert_eq!(h.len(), 3);
        assert_eq!([h.get(0), h.get(1), h.get(2), h.get(3)], [Some(&3), Some(&4), Some(&5), None]);
        *h.get_mut(0).unwrap() = 30;
        assert_eq!(h.get(0), Some(&30));
        h.clear();
        assert_eq!(h.len(), 0);
    }
}
