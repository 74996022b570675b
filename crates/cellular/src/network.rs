//! Comparator networks: sorting and selection, applied as swizzles over long tuples.
//!
//! A network is a list of layers; each layer is a set of disjoint comparators `(i, j)`,
//! `i < j`, that put the smaller key at `i`. As in the paper, a layer is applied to a whole
//! long tuple at once: one swizzle fetches every slot's partner, and each slot keeps the
//! smaller (low slot) or larger (high slot) of itself and its partner, payload and all. No
//! data-dependent branch exists: the same code runs in SIMD lanes and in a shader.
//!
//! [`Network::sorting`] is Batcher's odd-even merge sort (any length); [`Network::selection`]
//! keeps only the comparators that decide the first `k` outputs, or uses `k` insertion passes
//! when that is smaller. Both are checked by the 0-1 principle in the tests.

use worley_shade::{Real, Tuple};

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

/// A comparator network over `n` slots.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Network {
    n: usize,
    layers: Vec<Vec<(usize, usize)>>,
}

impl Network {
    /// Batcher's odd-even merge sort of `n` slots.
    #[must_use]
    pub fn sorting(n: usize) -> Network {
        let p2 = n.next_power_of_two();
        let mut comparators = Vec::new();
        // Knuth's formulation of Batcher's merge exchange: rounds p, k, j.
        let mut p = 1;
        while p < p2 {
            let mut k = p;
            while k >= 1 {
                let mut layer = Vec::new();
                let mut j = k % p;
                while j + k < p2 {
                    for i in 0..k.min(p2 - j - k) {
                        let (a, b) = (i + j, i + j + k);
                        if a / (2 * p) == b / (2 * p) && b < n {
                            // Slots at n and beyond would hold +inf: comparators there never swap.
                            layer.push((a, b));
                        }
                    }
                    j += 2 * k;
                }
                comparators.push(layer);
                k /= 2;
            }
            p *= 2;
        }
        Network { n, layers: comparators.into_iter().filter(|l| !l.is_empty()).collect() }.compacted()
    }

    /// A network whose first `k` outputs are the `k` smallest of `n` inputs, in order (the
    /// other outputs hold the rest in no order).
    #[must_use]
    pub fn selection(n: usize, k: usize) -> Network {
        let k = k.min(n);
        let pruned = Network::sorting(n).pruned(k);
        let insertion = Network::insertion(n, k);
        if insertion.comparators() < pruned.comparators() { insertion } else { pruned }
    }

    /// Sorts the first `k` slots, then bubbles each further slot into them.
    fn insertion(n: usize, k: usize) -> Network {
        let mut seq: Vec<(usize, usize)> = Vec::new();
        for layer in Network::sorting(k).layers {
            seq.extend(layer);
        }
        for m in k..n {
            seq.push((k - 1, m));
            for i in (0..k - 1).rev() {
                seq.push((i, i + 1));
            }
        }
        Network::from_sequence(n, &seq)
    }

    /// Only the comparators that can change the first `k` outputs.
    fn pruned(&self, k: usize) -> Network {
        let mut needed: Vec<bool> = (0..self.n).map(|i| i < k).collect();
        let mut layers: Vec<Vec<(usize, usize)>> = Vec::new();
        for layer in self.layers.iter().rev() {
            let keep: Vec<(usize, usize)> =
                layer.iter().copied().filter(|&(i, j)| needed[i] || needed[j]).collect();
            for &(i, j) in &keep {
                needed[i] = true;
                needed[j] = true;
            }
            layers.push(keep);
        }
        layers.reverse();
        Network { n: self.n, layers: layers.into_iter().filter(|l| !l.is_empty()).collect() }
    }

    /// Packs a sequence of comparators into layers, each as early as its slots allow.
    fn from_sequence(n: usize, seq: &[(usize, usize)]) -> Network {
        let mut ready = vec![0usize; n];
        let mut layers: Vec<Vec<(usize, usize)>> = Vec::new();
        for &(i, j) in seq {
            let l = ready[i].max(ready[j]);
            if layers.len() <= l {
                layers.resize(l + 1, Vec::new());
            }
            layers[l].push((i, j));
            ready[i] = l + 1;
            ready[j] = l + 1;
        }
        Network { n, layers }
    }

    fn compacted(self) -> Network {
        let seq: Vec<(usize, usize)> = self.layers.into_iter().flatten().collect();
        Network::from_sequence(self.n, &seq)
    }

    /// Number of slots.
    #[must_use]
    pub fn len(&self) -> usize {
        self.n
    }
    /// Whether the network has no slots.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }
    /// Number of comparators.
    #[must_use]
    pub fn comparators(&self) -> usize {
        self.layers.iter().map(Vec::len).sum()
    }
    /// The layers (each a set of disjoint comparators).
    #[must_use]
    pub fn layers(&self) -> &[Vec<(usize, usize)>] {
        &self.layers
    }

    /// Runs the network on a long tuple: per layer, one swizzle to the partners and a
    /// compare-select per slot.
    ///
    /// # Panics
    /// If `N` is not the network's length.
    #[inline(always)]
    #[must_use]
    pub fn apply<R: Real, T: Keyed<R>, const N: usize>(&self, t: Tuple<T, N>) -> Tuple<T, N> {
        assert_eq!(N, self.n, "network length");
        let mut t = t;
        for layer in &self.layers {
            let mut partner: [usize; N] = std::array::from_fn(|i| i);
            let mut low = [false; N];
            for &(i, j) in layer {
                partner[i] = j;
                partner[j] = i;
                low[i] = true;
            }
            let other = t.swizzle(partner);
            t = Tuple::from_fn(|s| {
                if partner[s] == s {
                    return t.0[s];
                }
                // Swap where the pair is out of order: the high slot's key is below the low's.
                let (mine, theirs) = (t.0[s], other.0[s]);
                let out_of_order =
                    if low[s] { theirs.key().lt(mine.key()) } else { mine.key().lt(theirs.key()) };
                T::select(out_of_order, theirs, mine)
            });
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(net: &Network, v: &[u32]) -> Vec<u32> {
        let mut v = v.to_vec();
        for layer in net.layers() {
            for &(i, j) in layer {
                if v[j] < v[i] {
                    v.swap(i, j);
                }
            }
        }
        v
    }

    /// The 0-1 principle: a network sorts (selects) every input iff it does so for all 2^n
    /// inputs of zeros and ones.
    fn zero_one_holds(net: &Network, k: usize) -> bool {
        let n = net.len();
        (0u32..1 << n).all(|bits| {
            let v: Vec<u32> = (0..n).map(|i| (bits >> i) & 1).collect();
            let out = run(net, &v);
            let mut sorted = v.clone();
            sorted.sort_unstable();
            out[..k] == sorted[..k]
        })
    }

    #[test]
    fn sorting_networks_sort_every_zero_one_input() {
        for n in 1..=16 {
            let net = Network::sorting(n);
            assert!(zero_one_holds(&net, n), "n = {n}");
            assert!(net.layers().iter().all(|l| {
                let mut seen = vec![false; n];
                l.iter().all(|&(i, j)| {
                    i < j && !std::mem::replace(&mut seen[i], true) && !std::mem::replace(&mut seen[j], true)
                })
            }));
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
}
