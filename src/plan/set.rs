//! Compact sets of stable orientations (bitsets over symmetry classes).

use rustc_hash::FxHashMap;

/// A set of symmetry classes of stable orientations, as a bitset: inline
/// up to 128 classes (no allocation to copy, hash or compare), boxed
/// beyond. Sets of one universe share a form; they compare as their words
/// do, lexicographically.
#[derive(Debug, Clone)]
pub struct ClassSet {
    words: Words,
}

#[derive(Debug, Clone)]
enum Words {
    Inline([u64; 2]),
    Boxed(Box<[u64]>),
}

impl PartialEq for ClassSet {
    fn eq(&self, other: &ClassSet) -> bool {
        match (&self.words, &other.words) {
            (Words::Inline(a), Words::Inline(b)) => a == b,
            _ => self.words() == other.words(),
        }
    }
}

impl Eq for ClassSet {}

impl std::hash::Hash for ClassSet {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        for &w in self.words() {
            state.write_u64(w);
        }
    }
}

impl PartialOrd for ClassSet {
    fn partial_cmp(&self, other: &ClassSet) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for ClassSet {
    fn cmp(&self, other: &ClassSet) -> std::cmp::Ordering {
        match (&self.words, &other.words) {
            (Words::Inline(a), Words::Inline(b)) => a[0].cmp(&b[0]).then(a[1].cmp(&b[1])),
            _ => self.words().cmp(other.words()),
        }
    }
}

impl ClassSet {
    /// The empty set over `n` classes.
    pub fn empty(n: usize) -> ClassSet {
        let words = if n <= 128 {
            Words::Inline([0; 2])
        } else {
            Words::Boxed(vec![0; n.div_ceil(64)].into_boxed_slice())
        };
        ClassSet { words }
    }

    fn words(&self) -> &[u64] {
        match &self.words {
            Words::Inline(w) => w,
            Words::Boxed(w) => w,
        }
    }

    fn words_mut(&mut self) -> &mut [u64] {
        match &mut self.words {
            Words::Inline(w) => w,
            Words::Boxed(w) => w,
        }
    }

    /// The set of all `n` classes.
    pub fn full(n: usize) -> ClassSet {
        let mut s = ClassSet::empty(n);
        for i in 0..n {
            s.insert(i);
        }
        s
    }

    /// Add class `i`.
    pub fn insert(&mut self, i: usize) {
        if let Some(w) = self.words_mut().get_mut(i / 64) {
            *w |= 1 << (i % 64);
        }
    }

    /// Remove class `i`.
    pub fn remove(&mut self, i: usize) {
        if let Some(w) = self.words_mut().get_mut(i / 64) {
            *w &= !(1 << (i % 64));
        }
    }

    /// Put class `i` in the set or take it out (without a branch).
    pub fn assign(&mut self, i: usize, present: bool) {
        if let Some(w) = self.words_mut().get_mut(i / 64) {
            let bit = 1 << (i % 64);
            *w = (*w & !bit) | (bit * u64::from(present));
        }
    }

    /// Whether class `i` is in the set.
    pub fn contains(&self, i: usize) -> bool {
        self.words()
            .get(i / 64)
            .is_some_and(|w| w & (1 << (i % 64)) != 0)
    }

    /// Whether every class of `self` is in `other` (same universe).
    pub fn is_subset(&self, other: &ClassSet) -> bool {
        self.words()
            .iter()
            .zip(other.words().iter())
            .all(|(a, b)| a & !b == 0)
    }

    /// The first 64 classes as a word.
    #[inline]
    pub fn word0(&self) -> u64 {
        self.words().first().copied().unwrap_or(0)
    }

    /// Make the first 64 classes `w`'s bits (the rest stay as they are).
    pub fn set_word0(&mut self, w: u64) {
        if let Some(x) = self.words_mut().first_mut() {
            *x = w;
        }
    }

    /// Number of classes in the set.
    pub fn len(&self) -> usize {
        self.words().iter().map(|w| w.count_ones() as usize).sum()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.words().iter().all(|w| *w == 0)
    }

    /// The classes in increasing order.
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.words().iter().enumerate().flat_map(|(k, &w)| {
            let mut w = w;
            std::iter::from_fn(move || {
                if w == 0 {
                    return None;
                }
                let b = w.trailing_zeros() as usize;
                w &= w - 1;
                Some(k * 64 + b)
            })
        })
    }

    /// The classes as a vector.
    pub fn to_vec(&self) -> Vec<usize> {
        self.iter().collect()
    }
}

/// The planners' node of each set seen, with its depth (the layered
/// search reads it for every range swept: beside the id, not in the
/// node): a table over every set when the part has at most
/// [`DENSE_CLASSES`] classes (a set is its bits), a hash map otherwise.
pub(crate) enum SetIndex {
    Dense(Vec<(u32, u32)>),
    Hashed(FxHashMap<ClassSet, (u32, u32)>),
}

/// The most classes whose sets [`SetIndex`] and the lower bounds' memo
/// table (`2^q` entries).
pub(crate) const DENSE_CLASSES: usize = 16;

impl SetIndex {
    pub(crate) fn new(q: usize) -> SetIndex {
        if q <= DENSE_CLASSES {
            SetIndex::Dense(vec![(u32::MAX, 0); 1 << q])
        } else {
            SetIndex::Hashed(FxHashMap::default())
        }
    }

    /// Whether `set` has a node.
    pub(crate) fn contains(&self, set: &ClassSet) -> bool {
        self.get(set).is_some()
    }

    /// The node of `set` and its depth.
    #[inline(always)]
    pub(crate) fn get(&self, set: &ClassSet) -> Option<(usize, usize)> {
        // (The table's lookup inlined in the searches' inner loops, the
        // map's not.)
        let (id, depth) = match self {
            SetIndex::Dense(t) => t[set.word0() as usize],
            SetIndex::Hashed(m) => Self::hashed(m, set)?,
        };
        (id != u32::MAX).then_some((id as usize, depth as usize))
    }

    #[inline(never)]
    fn hashed(m: &FxHashMap<ClassSet, (u32, u32)>, set: &ClassSet) -> Option<(u32, u32)> {
        m.get(set).copied()
    }

    pub(crate) fn insert(&mut self, set: &ClassSet, id: usize, depth: usize) {
        // (States and depths are bounded by `max_states`, far below 2^32.)
        let e = (id as u32, depth as u32);
        match self {
            SetIndex::Dense(t) => t[set.word0() as usize] = e,
            SetIndex::Hashed(m) => {
                m.insert(set.clone(), e);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bitset_basics() {
        let mut s = ClassSet::empty(130);
        assert!(s.is_empty());
        for i in [0, 5, 63, 64, 129] {
            s.insert(i);
        }
        assert_eq!(s.len(), 5);
        assert_eq!(s.to_vec(), vec![0, 5, 63, 64, 129]);
        assert!(s.contains(64) && !s.contains(65));
        assert_eq!(ClassSet::full(70).len(), 70);
        assert!(!s.contains(10_000));
    }
}
