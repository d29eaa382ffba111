//! A short history of samples ordered by their header stamps.
//!
//! Stamps, not arrival order, decide: DDS may deliver out of order, and a bag
//! replay may interleave topics differently from the live run.

use std::collections::VecDeque;

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sample<T> {
    pub t_ns: i64,
    pub value: T,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Inserted {
    New,
    /// A sample with the same stamp was there; the newer message replaced it.
    ReplacedDuplicate,
}

#[derive(Debug, Clone)]
pub(crate) struct StampedBuffer<T> {
    samples: VecDeque<Sample<T>>,
    capacity: usize,
}

impl<T: Copy> StampedBuffer<T> {
    pub fn new(capacity: usize) -> Self {
        StampedBuffer { samples: VecDeque::new(), capacity: capacity.max(1) }
    }

    pub fn insert(&mut self, t_ns: i64, value: T) -> Inserted {
        let i = self.samples.partition_point(|s| s.t_ns < t_ns);
        if let Some(s) = self.samples.get_mut(i).filter(|s| s.t_ns == t_ns) {
            s.value = value;
            return Inserted::ReplacedDuplicate;
        }
        self.samples.insert(i, Sample { t_ns, value });
        // The oldest go first when a burst overfills the buffer.
        while self.samples.len() > self.capacity {
            self.samples.pop_front();
        }
        Inserted::New
    }

    /// Drops samples stamped before `oldest_ns`.
    pub fn prune_before(&mut self, oldest_ns: i64) {
        while self.samples.front().is_some_and(|s| s.t_ns < oldest_ns) {
            self.samples.pop_front();
        }
    }

    /// The last sample at or before `t_ns` and the first after it.
    pub fn neighbours(&self, t_ns: i64) -> (Option<Sample<T>>, Option<Sample<T>>) {
        let i = self.samples.partition_point(|s| s.t_ns <= t_ns);
        let before = i.checked_sub(1).and_then(|j| self.samples.get(j)).copied();
        (before, self.samples.get(i).copied())
    }

    /// The sample nearest to `t_ns` (the earlier one on a tie).
    pub fn nearest(&self, t_ns: i64) -> Option<Sample<T>> {
        match self.neighbours(t_ns) {
            (Some(b), Some(a)) => Some(if t_ns.abs_diff(b.t_ns) <= a.t_ns.abs_diff(t_ns) { b } else { a }),
            (b, a) => b.or(a),
        }
    }

    pub fn newest(&self) -> Option<Sample<T>> {
        self.samples.back().copied()
    }

    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.samples.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ordered_by_stamp_with_duplicates_replaced() {
        let mut b = StampedBuffer::new(4);
        assert_eq!(b.insert(20, 'b'), Inserted::New);
        assert_eq!(b.insert(10, 'a'), Inserted::New);
        assert_eq!(b.insert(30, 'c'), Inserted::New);
        assert_eq!(b.insert(20, 'B'), Inserted::ReplacedDuplicate);
        assert_eq!(b.len(), 3);
        assert_eq!(b.neighbours(20), (Some(Sample { t_ns: 20, value: 'B' }), Some(Sample { t_ns: 30, value: 'c' })));
        assert_eq!(b.neighbours(5), (None, Some(Sample { t_ns: 10, value: 'a' })));
        assert_eq!(b.neighbours(35), (Some(Sample { t_ns: 30, value: 'c' }), None));
        assert_eq!(b.nearest(24).map(|s| s.value), Some('B'));
        assert_eq!(b.nearest(26).map(|s| s.value), Some('c'));
        assert_eq!(b.nearest(25).map(|s| s.value), Some('B'));
        b.insert(40, 'd');
        b.insert(50, 'e');
        assert_eq!(b.len(), 4);
        assert_eq!(b.nearest(0).map(|s| s.value), Some('B'));
        b.prune_before(45);
        assert_eq!(b.len(), 1);
        assert_eq!(b.newest().map(|s| s.value), Some('e'));
    }
}
