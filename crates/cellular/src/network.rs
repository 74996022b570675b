//! Comparator networks: sorting and selection, applied as swizzles over long tuples.
//!
//! A network is a list of layers; each layer is a set of disjoint comparators `(i, j)`,
//! `i < j`, that put the smaller key at `i`. As in the paper, a layer acts on a whole long
//! tuple at once: the swizzle of its low slots and the swizzle of their partners are compared,
//! and each pair keeps the smaller at the low slot and the larger at the high one, payload and
//! all. No data-dependent branch exists: the same code runs in SIMD lanes and in a shader.
//!
//! Networks are built by `const fn`s, so the one the search uses is a compile-time constant
//! ([`Selection`]): small ones compile to straight-line compare-and-blend code with every
//! swizzle index known, larger ones to short loops ([`Selection::apply`]). Where the network
//! allows (a minimum, or an insertion network), [`Selection::streamed`] gives the same bits
//! from candidates made one at a time, as the network takes them.
//! [`Network::sorting`] is Batcher's odd-even merge sort (any length); [`Network::selection`]
//! keeps only the comparators that decide the first `k` outputs, or uses `k` insertion passes
//! when that is smaller. Both are checked by the 0-1 principle, and the insertion networks
//! (stable, so that a renderer may skip candidates that cannot be among the `k` best) against
//! a stable sort on keys with ties.

use worley_shade::{Real, Tuple, array};

/// Something a comparator network can sort: a key and whatever travels with it.
pub trait Keyed<R: Real>: Copy {
    /// The sort key (smaller first).
    fn key(&self) -> R;
    /// `m ? a : b` for the whole value.
    fn select(m: R::M, a: Self, b: Self) -> Self;
}

impl<R: Real> Keyed<R> for R {
    #[inline(always)]
    fn key(&self) -> R {
        *self
    }
    #[inline(always)]
    fn select(m: R::M, a: Self, b: Self) -> Self {
        R::select(m, a, b)
    }
}

/// Most slots a network can have.
pub const MAX_SLOTS: usize = 128;
const MAX_COMPARATORS: usize = 1024;
const MAX_LAYERS: usize = 256;

/// A comparator network over at most [`MAX_SLOTS`] slots, in layers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Network {
    n: usize,
    pairs: [(u8, u8); MAX_COMPARATORS],
    count: usize,
    /// One past the last comparator of each layer.
    ends: [u16; MAX_LAYERS],
    depth: usize,
}

impl Network {
    const fn empty(n: usize) -> Network {
        assert!(n <= MAX_SLOTS, "too many slots for a network");
        Network { n, pairs: [(0, 0); MAX_COMPARATORS], count: 0, ends: [0; MAX_LAYERS], depth: 0 }
    }

    /// Packs a sequence of comparators into layers, each as early as its slots allow.
    const fn layered(n: usize, seq: &[(u8, u8); MAX_COMPARATORS], len: usize) -> Network {
        let mut ready = [0usize; MAX_SLOTS];
        let mut layer_of = [0usize; MAX_COMPARATORS];
        let mut depth = 0;
        let mut c = 0;
        while c < len {
            let (i, j) = (seq[c].0 as usize, seq[c].1 as usize);
            let l = if ready[i] > ready[j] { ready[i] } else { ready[j] };
            layer_of[c] = l;
            ready[i] = l + 1;
            ready[j] = l + 1;
            if l + 1 > depth {
                depth = l + 1;
            }
            c += 1;
        }
        assert!(depth <= MAX_LAYERS, "network too deep");
        let mut net = Network::empty(n);
        let mut l = 0;
        while l < depth {
            let mut c = 0;
            while c < len {
                if layer_of[c] == l {
                    net.pairs[net.count] = seq[c];
                    net.count += 1;
                }
                c += 1;
            }
            net.ends[l] = net.count as u16;
            l += 1;
        }
        net.depth = depth;
        net
    }

    /// Batcher's odd-even merge sort of `n` slots.
    #[must_use]
    pub const fn sorting(n: usize) -> Network {
        let mut p2 = 1;
        while p2 < n {
            p2 *= 2;
        }
        let mut seq = [(0u8, 0u8); MAX_COMPARATORS];
        let mut len = 0;
        // Knuth's formulation of Batcher's merge exchange: rounds p, k, j.
        let mut p = 1;
        while p < p2 {
            let mut k = p;
            while k >= 1 {
                let mut j = k % p;
                while j + k < p2 {
                    let mut i = 0;
                    while i < k && i < p2 - j - k {
                        let (a, b) = (i + j, i + j + k);
                        // Slots at n and beyond would hold +inf: comparators there never swap.
                        if a / (2 * p) == b / (2 * p) && b < n {
                            seq[len] = (a as u8, b as u8);
                            len += 1;
                        }
                        i += 1;
                    }
                    j += 2 * k;
                }
                k /= 2;
            }
            p *= 2;
        }
        Network::layered(n, &seq, len)
    }

    /// A network whose first `k` outputs are the `k` smallest of `n` inputs, in order (the
    /// other outputs hold the rest in no order).
    #[must_use]
    pub const fn selection(n: usize, k: usize) -> Network {
        Network::selection_chosen(n, k).0
    }

    /// Whether [`Network::selection`] of `k` out of `n` is the insertion network: an insertion
    /// sort of the first `k` slots and then, for each further slot `m`, the comparators
    /// `(k - 1, m)`, `(k - 2, k - 1)`, ..., `(0, 1)`, because that takes fewer comparators than
    /// the pruned sort. It is stable: of equal keys, the earlier slot's comes first.
    #[must_use]
    pub const fn selects_by_insertion(n: usize, k: usize) -> bool {
        Network::selection_chosen(n, k).1
    }

    /// The selection network and whether it is the insertion network, each candidate built
    /// once.
    const fn selection_chosen(n: usize, k: usize) -> (Network, bool) {
        let k = if k < n { k } else { n };
        let inserting = Network::insertion(n, k);
        let pruned = Network::sorting(n).pruned(k);
        if inserting.count < pruned.count { (inserting, true) } else { (pruned, false) }
    }

    /// Bubbles each slot in turn into the sorted first ones, keeping `k`: slot `m` is compared
    /// with slot `min(m, k) - 1`, then `(i - 1, i)` for `i` from there down to 1. (The first
    /// `k` slots are so sorted by insertion.) A value moves only past strictly larger keys, so
    /// the network is stable: of equal keys the earlier slot's comes first, and its first `k`
    /// outputs are the `k` least by key and then slot, whatever else the other slots hold.
    const fn insertion(n: usize, k: usize) -> Network {
        let mut seq = [(0u8, 0u8); MAX_COMPARATORS];
        let mut len = 0;
        let mut m = 1;
        while m < n {
            let top = if m < k { m } else { k };
            seq[len] = ((top - 1) as u8, m as u8);
            len += 1;
            let mut i = top - 1;
            while i > 0 {
                seq[len] = ((i - 1) as u8, i as u8);
                len += 1;
                i -= 1;
            }
            m += 1;
        }
        Network::layered(n, &seq, len)
    }

    /// Only the comparators that can change the first `k` outputs.
    const fn pruned(&self, k: usize) -> Network {
        let mut needed = [false; MAX_SLOTS];
        let mut s = 0;
        while s < k {
            needed[s] = true;
            s += 1;
        }
        let mut keep = [false; MAX_COMPARATORS];
        let mut c = self.count;
        while c > 0 {
            c -= 1;
            let (i, j) = (self.pairs[c].0 as usize, self.pairs[c].1 as usize);
            if needed[i] || needed[j] {
                keep[c] = true;
                needed[i] = true;
                needed[j] = true;
            }
        }
        let mut seq = [(0u8, 0u8); MAX_COMPARATORS];
        let mut len = 0;
        let mut c = 0;
        while c < self.count {
            if keep[c] {
                seq[len] = self.pairs[c];
                len += 1;
            }
            c += 1;
        }
        Network::layered(self.n, &seq, len)
    }

    /// Number of slots.
    #[must_use]
    pub const fn len(&self) -> usize {
        self.n
    }
    /// Whether the network has no slots.
    #[must_use]
    pub const fn is_empty(&self) -> bool {
        self.n == 0
    }
    /// Number of comparators.
    #[must_use]
    pub const fn comparators(&self) -> usize {
        self.count
    }
    /// Number of layers.
    #[must_use]
    pub const fn depth(&self) -> usize {
        self.depth
    }
    /// The comparators of layer `l`.
    #[must_use]
    pub fn layer(&self, l: usize) -> &[(u8, u8)] {
        let start = if l == 0 { 0 } else { self.ends[l - 1] as usize };
        &self.pairs[start..self.ends[l] as usize]
    }
}

/// The selection network of `K` out of `N`, as a compile-time constant.
pub struct Selection<const N: usize, const K: usize>;

impl<const N: usize, const K: usize> Selection<N, K> {
    const CHOSEN: (Network, bool) = Network::selection_chosen(N, K);
    /// The network.
    pub const NETWORK: Network = Self::CHOSEN.0;

    /// Whether [`Selection::streamed`] makes each candidate where the network takes it: for
    /// `K = 1`, and for insertion networks.
    pub const STREAMS: bool = K == 1 || Self::CHOSEN.1;

    /// The `K` smallest of the `N` candidates that `candidate` makes, in order: the bits of
    /// [`Selection::apply`] on them, ties included. Where the network [streams](Self::STREAMS),
    /// each candidate is made where it enters, [`insert`]ed into the `K` best, so only those
    /// are live at once: kernels keep them in registers instead of writing all `N` out first.
    /// (For `K = 1` that is a running minimum. The network there is a tournament, not an
    /// insertion network, but its comparators keep the lower slot on equal keys, so it too
    /// keeps the first of equal keys.)
    #[inline(always)]
    #[must_use]
    pub fn streamed<R: Real, T: Keyed<R>>(candidate: impl Fn(usize) -> T) -> [T; K] {
        if const { !Self::STREAMS } {
            return Self::apply(Tuple::from_fn(candidate));
        }
        // Not `array(&candidate)`: with a closure passed by reference, rustc 1.95 left
        // `<&F as FnMut>::call_mut` uninlined in such kernels, and the release link failed.
        #[allow(clippy::redundant_closure)]
        let mut best = sorted_by_insertion(array(
            #[inline(always)]
            |i| candidate(i),
        ));
        for n in K..N {
            insert(&mut best, candidate(n));
        }
        best
    }

    /// The `K` smallest, in order, of the candidates whose bits are set in `among` (candidate
    /// `n` at bit `n`; at least `K` of them): [`Selection::streamed`]'s bits, ties included,
    /// where every candidate left out has a larger key, in every lane, than the `K`-th least
    /// of those in `among`. Where the network streams, it keeps the `K` least by key and then
    /// by index (it is stable), and what this skips is never among those. A kernel that can
    /// bound the keys visits only the candidates that may be among the `K` nearest.
    #[inline(always)]
    #[must_use]
    pub fn streamed_among<R: Real, T: Keyed<R>>(among: u32, candidate: impl Fn(usize) -> T) -> [T; K] {
        assert!(Self::STREAMS && N <= 32, "a streamed selection of at most 32"); // Folds away.
        debug_assert!(
            among.count_ones() as usize >= K && among.checked_shr(N as u32).unwrap_or(0) == 0,
            "{among:#x} of {N}, {K} kept"
        );
        let mut rest = among;
        let mut best = sorted_by_insertion(array(
            #[inline(always)]
            |_| {
                let n = rest.trailing_zeros() as usize;
                rest &= rest - 1;
                candidate(n)
            },
        ));
        while rest != 0 {
            insert(&mut best, candidate(rest.trailing_zeros() as usize));
            rest &= rest - 1;
        }
        best
    }

    /// The `K` smallest of `t`, in order: the network run on the long tuple.
    ///
    /// A layer of the network is the paper's pair of swizzles (the low slots and their
    /// partners) and a compare-select; since its comparators are disjoint, it is written back
    /// slot pair by slot pair, which is the same result without copying the untouched slots.
    /// The comparators are stored layer after layer, so running them in order runs the layers
    /// in order. How they run depends on the network, decided when the code is instantiated:
    ///
    /// - up to [`UNROLLED`] comparators (the 2D networks, the 3D one for F1): written out one by
    ///   one, straight-line code with constant slots, kept in registers where they fit;
    /// - an insertion network ([`Network::selects_by_insertion`]; the 3D and 4D ones for F2 and
    ///   beyond): its comparators in their order, as a loop of [`insert`]s of the further
    ///   slots. The `K` best stay in registers and the other slots are only read: the same
    ///   bits as the layers, at a fraction of their cost in loads and stores (a layer loop took
    ///   70% of a 3D F2 render);
    /// - any other: layer by layer, as a loop, which keeps its code (and compile time) small.
    #[inline(always)]
    #[must_use]
    pub fn apply<R: Real, T: Keyed<R>>(t: Tuple<T, N>) -> [T; K] {
        const { assert!(K <= N, "a selection keeps at most its inputs") };
        if const { Self::NETWORK.count > UNROLLED && Self::CHOSEN.1 } {
            let mut best = sorted_by_insertion(array(
                #[inline(always)]
                |i| t.0[i],
            ));
            for &slot in &t.0[K..] {
                insert(&mut best, slot);
            }
            return best;
        }
        let mut t = t;
        if const { Self::NETWORK.count <= UNROLLED } {
            /// Comparator `c` of the network, if it has one, with its slots as constants.
            macro_rules! unrolled {
                ($($c:literal)*) => {
                    $(
                        if const { $c < Self::NETWORK.count } {
                            compare_at(&mut t, const { Self::NETWORK.pairs[$c] });
                        }
                    )*
                };
            }
            unrolled!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31);
        } else {
            let net = &Self::NETWORK;
            for l in 0..net.depth {
                for &pair in net.layer(l) {
                    compare_at(&mut t, pair);
                }
            }
        }
        array(
            #[inline(always)]
            |k| t.0[k],
        )
    }
}

/// `t` sorted by insertion, stably: the outputs of the first comparators of an insertion
/// network ([`Network::selects_by_insertion`]), `(m - 1, m)` down to `(0, 1)` for each slot `m`,
/// each slot shifted into the sorted ones before it ([`shifted_in`]).
#[inline(always)]
fn sorted_by_insertion<R: Real, T: Keyed<R>, const K: usize>(t: [T; K]) -> [T; K] {
    let mut t = t;
    for m in 1..K {
        t = shifted_in(t, m, t[m]);
    }
    t
}

/// Inserts `c` into the sorted `best`, dropping the largest: the outputs of the insertion
/// network's comparators for one further slot, `(K - 1, c)` (whose loser is never read again)
/// and then `(i - 1, i)` for `i` from `K - 1` down to 1. Of equal keys, the earlier stays in
/// front. For `K` of 3 or more, each slot is chosen from comparisons of `c` with the slots, all
/// independent, rather than comparator after comparator: the same bits, in a shorter chain.
#[inline(always)]
pub fn insert<R: Real, T: Keyed<R>, const K: usize>(best: &mut [T; K], c: T) {
    if K <= 2 {
        // Comparator after comparator: exact 2D F2 from tables took 4.1 ns a sample so against
        // 5.1 shifted in (session 36, AVX2, one thread). From K = 3 on, LLVM compiles their
        // in-place selects to masked stores.
        (best[K - 1], _) = compare(best[K - 1], c);
        for i in (1..K).rev() {
            (best[i - 1], best[i]) = compare(best[i - 1], best[i]);
        }
    } else {
        *best = shifted_in(*best, K, c);
    }
}

/// `c` inserted into `t`'s first `len` slots, which are sorted, as the comparators
/// `(len - 1, c)`, then `(i - 1, i)` down to `(0, 1)` leave them: `c` goes behind every key not
/// above its own, the slots from there on move up one (the last of them is dropped where
/// `len = K`), the rest stay. Each output is chosen from its slot, the one before and `c` by
/// comparisons of `c` with the slots, all independent, instead of comparator after comparator:
/// the same bits in a shorter chain, and (as LLVM compiles the comparators' in-place selects
/// on AVX2) without masked stores, which Zen microcodes.
#[inline(always)]
fn shifted_in<R: Real, T: Keyed<R>, const K: usize>(t: [T; K], len: usize, c: T) -> [T; K] {
    let mut out = t;
    // Whether `c` goes in front of the slot before, which so moves up into this one.
    let mut in_front_before = None;
    for i in 0..K.min(len + 1) {
        let (here, in_front) = if i < len {
            let in_front = c.key().lt(t[i].key());
            (T::select(in_front, c, t[i]), Some(in_front))
        } else {
            (c, None)
        };
        out[i] = match in_front_before {
            Some(m) => T::select(m, t[i - 1], here),
            None => here,
        };
        in_front_before = in_front;
    }
    out
}

/// One comparator on a pair of values: `(lo, hi)` in order, swapped where the high one's key
/// is below the low one's.
#[inline(always)]
fn compare<R: Real, T: Keyed<R>>(lo: T, hi: T) -> (T, T) {
    let swap = hi.key().lt(lo.key());
    (T::select(swap, hi, lo), T::select(swap, lo, hi))
}

/// One comparator on slots `(i, j)` of a tuple, in place.
#[inline(always)]
fn compare_at<R: Real, T: Keyed<R>, const N: usize>(t: &mut Tuple<T, N>, (i, j): (u8, u8)) {
    let (i, j) = (i as usize, j as usize);
    (t.0[i], t.0[j]) = compare(t.0[i], t.0[j]);
}

/// The most comparators a network may have to be written out by [`Selection::apply`] (the 2D
/// networks and the 3D one for F1).
pub const UNROLLED: usize = 32;
const _: () = assert!(UNROLLED == 32, "Selection::apply writes out 32 comparators");

#[cfg(test)]
mod tests {
    use super::*;

    /// `net` run on `v`, comparator after comparator, layer after layer.
    fn run<T: Keyed<f32>>(net: &Network, v: &[T]) -> Vec<T> {
        let mut v = v.to_vec();
        for l in 0..net.depth() {
            for &(i, j) in net.layer(l) {
                let (i, j) = (i as usize, j as usize);
                (v[i], v[j]) = compare(v[i], v[j]);
            }
        }
        v
    }

    /// The 0-1 principle: a network sorts (selects) every input iff it does so for all 2^n
    /// inputs of zeros and ones.
    fn zero_one_holds(net: &Network, k: usize) -> bool {
        let n = net.len();
        (0u32..1 << n).all(|bits| {
            let v: Vec<f32> = (0..n).map(|i| ((bits >> i) & 1) as f32).collect();
            let out = run(net, &v);
            let mut sorted = v.clone();
            sorted.sort_by(f32::total_cmp);
            out[..k] == sorted[..k]
        })
    }

    #[test]
    fn sorting_networks_sort_every_zero_one_input() {
        for n in 1..=16 {
            let net = Network::sorting(n);
            assert!(zero_one_holds(&net, n), "n = {n}");
            for l in 0..net.depth() {
                let mut seen = vec![false; n];
                for &(i, j) in net.layer(l) {
                    assert!(i < j && !seen[i as usize] && !seen[j as usize], "layers are disjoint");
                    seen[i as usize] = true;
                    seen[j as usize] = true;
                }
            }
        }
        assert_eq!(Network::sorting(8).comparators(), 19);
    }

    #[test]
    fn selection_networks_select_every_zero_one_input() {
        for n in 1..=16 {
            for k in 1..=n.min(6) {
                let net = Network::selection(n, k);
                assert!(zero_one_holds(&net, k), "n = {n}, k = {k}");
                assert!(net.comparators() <= Network::sorting(n).comparators());
            }
        }
        assert_eq!(Network::selection(9, 1).comparators(), 8, "a minimum over 9 needs 8");
    }

    /// A key with a payload: the payload must travel with its key.
    #[derive(Clone, Copy, Debug)]
    struct Tagged {
        key: f32,
        tag: u32,
    }
    impl Keyed<f32> for Tagged {
        fn key(&self) -> f32 {
            self.key
        }
        fn select(m: bool, a: Self, b: Self) -> Self {
            if m { a } else { b }
        }
    }

    /// `N` keys with payloads (each its slot), key `key(bits, slot)` from a xorshift `state`.
    fn tagged<const N: usize>(state: &mut u32, key: impl Fn(u32, usize) -> f32) -> Tuple<Tagged, N> {
        Tuple::from_fn(|i| {
            *state ^= *state << 13;
            *state ^= *state >> 17;
            *state ^= *state << 5;
            Tagged { key: key(*state, i), tag: i as u32 }
        })
    }

    /// `$check::<N, k>($seed)` for every `k` up to 4: networks written out or looped, as their
    /// sizes say.
    macro_rules! up_to_four {
        ($check:ident, $n:literal, $seed:expr) => {
            $check::<$n, 1>($seed);
            $check::<$n, 2>($seed);
            $check::<$n, 3>($seed);
            $check::<$n, 4>($seed);
        };
    }

    fn check_random<const N: usize, const K: usize>(seed: u32) {
        let mut state = seed.wrapping_mul(0x9e37_79b9) | 1;
        for _ in 0..200 {
            // Distinct keys, so the order (and so each payload's place) is unique.
            let t = tagged::<N>(&mut state, |bits, i| (bits >> 8) as f32 + i as f32 / N as f32);
            let out = Selection::<N, K>::apply::<f32, Tagged>(t);
            let mut want = t.0.to_vec();
            want.sort_by(|a, b| a.key.total_cmp(&b.key));
            for (got, w) in out.iter().zip(&want) {
                assert_eq!((got.key, got.tag), (w.key, w.tag), "n = {N}, k = {K}");
            }
        }
    }

    #[test]
    fn networks_agree_with_slice_sort_on_random_keys_with_payloads() {
        up_to_four!(check_random, 5, 1);
        up_to_four!(check_random, 9, 2);
        up_to_four!(check_random, 27, 3);
        up_to_four!(check_random, 81, 4);
        check_random::<16, 16>(5);
    }

    /// The `K` least of `t` by key, then by slot (a stable sort's first `K`).
    fn stable_least<const N: usize, const K: usize>(t: &Tuple<Tagged, N>) -> [(f32, u32); K] {
        let mut all = t.0.to_vec();
        all.sort_by(|a, b| a.key.total_cmp(&b.key));
        array(|k| (all[k].key, all[k].tag))
    }

    /// `Selection::streamed` against `Selection::apply` on keys with many ties, payloads
    /// telling equal keys apart: the same candidates out, in the same order; and where a
    /// selection streams (minima, insertion networks), the `K` least by key and then by slot.
    /// On every input of keys 0 to 2 up to 9 slots, and on random keys of four values.
    fn check_streamed<const N: usize, const K: usize>(seed: u32) {
        let check = |t: Tuple<Tagged, N>| {
            let seen = |c: [Tagged; K]| c.map(|c| (c.key, c.tag));
            let (streamed, applied) =
                (seen(Selection::<N, K>::streamed(|n| t.0[n])), seen(Selection::<N, K>::apply(t)));
            assert_eq!(streamed, applied, "n = {N}, k = {K}, keys {:?}", t.0.map(|c| c.key));
            if Selection::<N, K>::STREAMS {
                assert_eq!(applied, stable_least::<N, K>(&t), "n = {N}, k = {K}: not stable");
            }
        };
        if N <= 9 {
            for code in 0..3u32.pow(N as u32) {
                check(Tuple::from_fn(|i| Tagged {
                    key: (code / 3u32.pow(i as u32) % 3) as f32,
                    tag: i as u32,
                }));
            }
        }
        let mut state = seed.wrapping_mul(0x9e37_79b9) | 1;
        for _ in 0..2000 {
            check(tagged::<N>(&mut state, |bits, _| (bits >> 30) as f32));
        }
    }

    #[test]
    fn streamed_selections_give_the_networks_bits_and_keep_the_earlier_of_equal_keys() {
        check_streamed::<3, 1>(1);
        check_streamed::<3, 2>(1);
        check_streamed::<3, 3>(1);
        up_to_four!(check_streamed, 5, 2);
        up_to_four!(check_streamed, 9, 3);
        up_to_four!(check_streamed, 27, 4);
        up_to_four!(check_streamed, 81, 5);
        // Where candidates are made as they enter: every minimum, and the insertion networks
        // (2D F2 and F3, 3D F2 to F4), which the region renderer streams. (Checked when the
        // test compiles.)
        const {
            assert!(Selection::<9, 1>::STREAMS && Selection::<27, 1>::STREAMS && Selection::<81, 1>::STREAMS);
            assert!(Selection::<9, 2>::STREAMS && Selection::<9, 3>::STREAMS);
            assert!(
                Selection::<27, 2>::STREAMS && Selection::<27, 3>::STREAMS && Selection::<27, 4>::STREAMS
            );
            assert!(!Selection::<9, 4>::STREAMS, "the pruned sort takes fewer comparators there");
        }
    }

    /// `Selection::streamed_among` against `Selection::streamed` on keys with many ties, every
    /// candidate left out larger than the `K`-th least key.
    fn check_among<const N: usize, const K: usize>(seed: u32) {
        if !Selection::<N, K>::STREAMS {
            return;
        }
        let mut state = seed.wrapping_mul(0x9e37_79b9) | 1;
        for _ in 0..2000 {
            let t = tagged::<N>(&mut state, |bits, _| (bits >> 30) as f32);
            let mut keys = t.0.map(|c| c.key);
            keys.sort_by(f32::total_cmp);
            // Every candidate up to the `K`-th least key, and any others the state's bits pick.
            let among = (0..N).fold(state & ((1u64 << N) - 1) as u32, |m, n| {
                if t.0[n].key <= keys[K - 1] { m | 1 << n } else { m }
            });
            let seen = |c: [Tagged; K]| c.map(|c| (c.key, c.tag));
            assert_eq!(
                seen(Selection::<N, K>::streamed_among::<f32, Tagged>(among, |n| {
                    assert!(among & 1 << n != 0, "only candidates in {among:#x}, not {n}");
                    t.0[n]
                })),
                seen(Selection::<N, K>::streamed::<f32, Tagged>(|n| t.0[n])),
                "n = {N}, k = {K}, among {among:#x}, keys {:?}",
                t.0.map(|c| c.key)
            );
        }
    }

    #[test]
    fn selections_among_the_candidates_that_can_win_are_those_of_all() {
        check_among::<3, 1>(1);
        up_to_four!(check_among, 9, 2);
        up_to_four!(check_among, 27, 3);
        check_among::<32, 1>(4);
        check_among::<32, 4>(5);
    }

    /// [`sorted_by_insertion`] and [`insert`] (for `k` of 3 or more) compute each slot from
    /// comparisons with the candidate ([`shifted_in`]), not comparator by comparator: the same
    /// keys and payloads as the insertion network's comparators, on keys with many ties,
    /// whether or not the selection chooses that network.
    fn check_shifted_in<const N: usize, const K: usize>(seed: u32) {
        let mut state = seed.wrapping_mul(0x9e37_79b9) | 1;
        for _ in 0..2000 {
            let t = tagged::<N>(&mut state, |bits, _| (bits >> 30) as f32);
            let mut best = sorted_by_insertion::<f32, Tagged, K>(array(|i| t.0[i]));
            for &c in &t.0[K..] {
                insert(&mut best, c);
            }
            let by_comparators = run(&Network::insertion(N, K), &t.0);
            let seen = |c: &[Tagged]| c.iter().map(|c| (c.key, c.tag)).collect::<Vec<_>>();
            assert_eq!(seen(&best), seen(&by_comparators[..K]), "n = {N}, k = {K}");
        }
    }

    #[test]
    fn insertion_by_shifting_gives_the_comparators_bits() {
        up_to_four!(check_shifted_in, 5, 6);
        up_to_four!(check_shifted_in, 9, 7);
        up_to_four!(check_shifted_in, 27, 8);
    }

    #[test]
    fn insert_keeps_the_k_best_in_order_and_equal_keys_in_arrival_order() {
        let tagged = |key, tag| Tagged { key, tag };
        let seen = |best: &[Tagged; 3]| best.map(|c| (c.key, c.tag));
        let mut best = [tagged(1.0, 0), tagged(3.0, 1), tagged(3.0, 2)];
        insert(&mut best, tagged(2.0, 3));
        assert_eq!(seen(&best), [(1.0, 0), (2.0, 3), (3.0, 1)]);
        insert(&mut best, tagged(2.0, 4));
        assert_eq!(seen(&best), [(1.0, 0), (2.0, 3), (2.0, 4)]);
        insert(&mut best, tagged(2.0, 5));
        assert_eq!(seen(&best), [(1.0, 0), (2.0, 3), (2.0, 4)], "a tie with the last is dropped");
        insert(&mut best, tagged(0.5, 6));
        assert_eq!(seen(&best), [(0.5, 6), (1.0, 0), (2.0, 3)]);
    }

    #[test]
    fn the_search_networks_fit() {
        // The shapes the basis functions use: n = 3, 5, 9, 27, 81; k up to 4.
        for n in [3, 5, 9, 27, 81] {
            for k in 1..=4.min(n) {
                let net = Network::selection(n, k);
                assert!(net.comparators() > 0 && net.comparators() < MAX_COMPARATORS);
            }
        }
        // Each of `Selection::apply`'s three ways is taken, as its docs say.
        assert!(Selection::<27, 1>::NETWORK.comparators() <= UNROLLED);
        assert!(Selection::<27, 2>::NETWORK.comparators() > UNROLLED && Network::selects_by_insertion(27, 2));
        assert!(
            Selection::<16, 16>::NETWORK.comparators() > UNROLLED && !Network::selects_by_insertion(16, 16)
        );
    }
}
