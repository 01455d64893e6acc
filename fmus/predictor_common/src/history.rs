//! A bounded history of (heave, pitch) samples, oldest first.

use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// The last `capacity` samples `[heave_m, pitch_rad]`, oldest first.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct History {
    capacity: usize,
    buf: VecDeque<[f64; 2]>,
}

impl History {
    /// An empty history keeping at most `capacity` samples (at least 1).
    pub fn new(capacity: usize) -> Self {
        let capacity = capacity.max(1);
        History {
            capacity,
            buf: VecDeque::with_capacity(capacity + 1),
        }
    }
    /// Append the newest sample, dropping the oldest beyond `capacity`.
    pub fn push(&mut self, s: [f64; 2]) {
        self.buf.push_back(s);
        while self.buf.len() > self.capacity {
            self.buf.pop_front();
        }
    }
    /// Capacity within the weights bounds and at most `capacity` samples held (a history
    /// restored from a serialised state is checked with this).
    pub fn is_consistent(&self) -> bool {
        self.capacity >= 1
            && self.capacity <= crate::weights::MAX_SIZE + 1
            && self.buf.len() <= self.capacity
    }
    /// Number of samples held.
    pub fn len(&self) -> usize {
        self.buf.len()
    }
    /// True when no sample is held.
    pub fn is_empty(&self) -> bool {
        self.buf.is_empty()
    }
    /// Maximum number of samples held.
    pub fn capacity(&self) -> usize {
        self.capacity
    }
    /// The newest sample, if any.
    pub fn last(&self) -> Option<[f64; 2]> {
        self.buf.back().copied()
    }
    /// The held samples as one contiguous slice, oldest first.
    pub fn as_slice(&mut self) -> &[[f64; 2]] {
        self.buf.make_contiguous()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn keeps_the_newest_in_order() {
        let mut h = History::new(3);
        for i in 0..5 {
            h.push([i as f64, -(i as f64)]);
        }
        assert_eq!(h.len(), 3);
        assert_eq!(h.as_slice(), &[[2.0, -2.0], [3.0, -3.0], [4.0, -4.0]]);
        assert_eq!(h.last(), Some([4.0, -4.0]));
    }
}
