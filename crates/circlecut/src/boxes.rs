//! [`BoxTree`]: a static packed R-tree of axis-aligned boxes, for finding every pair of boxes that
//! overlap in `O(n log n + pairs)` whatever their layout. A sweep along x is quadratic when many
//! boxes share an x-range (a hatch of long parallel lines); a tree sorted along a Hilbert curve is
//! not. The layout is Flatbush's: items sorted by the Hilbert index of their centres, 16 to a node,
//! every level in one array.

/// An axis-aligned box: `[min_x, min_y, max_x, max_y]`, finite.
pub(crate) type Bounds = [f64; 4];

/// Children per node: wide nodes keep the tree shallow and its arrays small.
const NODE: usize = 16;

use crate::kernel::threads::Threads;

/// Trees of fewer items than this find their pairs on one thread: below it, handing work to other
/// threads costs more than it saves.
const PARALLEL_ITEMS: usize = 1 << 15;

/// A static R-tree over a list of boxes, queried by box.
pub(crate) struct BoxTree {
    /// Every node's box, the leaves (the items in Hilbert order) first, then each level up to the root.
    boxes: Vec<Bounds>,
    /// For a leaf, the item's index in the input; for a node, the position of its first child.
    index: Vec<usize>,
    /// Where each level ends in `boxes`: the leaves end at the number of items, the root level last.
    level_ends: Vec<usize>,
}

impl BoxTree {
    /// The tree of `items` (item `k` is `items[k]`).
    pub(crate) fn new(items: &[Bounds]) -> Self {
        let n = items.len();
        let mut level_ends = vec![n];
        let (mut count, mut total) = (n, n);
        while count > 1 || (n > 0 && level_ends.len() == 1) {
            count = count.div_ceil(NODE);
            total += count;
            level_ends.push(total);
        }
        let mut order: Vec<(u32, usize)> = Vec::with_capacity(n);
        if n > 0 {
            let extent = items.iter().fold(items[0], |a, b| union(a, *b));
            let span = |lo: f64, hi: f64| if hi > lo { f64::from(u16::MAX) / (hi - lo) } else { 0.0 };
            let (sx, sy) = (span(extent[0], extent[2]), span(extent[1], extent[3]));
            for (k, b) in items.iter().enumerate() {
                // In [0, 65535] by construction; `as` saturates and maps nothing to NaN (the boxes are finite).
                let x = ((0.5 * (b[0] + b[2]) - extent[0]) * sx) as u32;
                let y = ((0.5 * (b[1] + b[3]) - extent[1]) * sy) as u32;
                order.push((hilbert(x, y), k));
            }
        }
        sort_large(&mut order);
        let mut boxes = Vec::with_capacity(total);
        let mut index = Vec::with_capacity(total);
        for &(_, k) in &order {
            boxes.push(items[k]);
            index.push(k);
        }
        let mut start = 0;
        for &end in &level_ends[..level_ends.len() - 1] {
            let mut first = start;
            while first < end {
                let last = (first + NODE).min(end);
                boxes.push(boxes[first + 1..last].iter().fold(boxes[first], |a, b| union(a, *b)));
                index.push(first);
                first = last;
            }
            start = end;
        }
        BoxTree { boxes, index, level_ends }
    }

    /// Calls `found` with every item whose box meets `query` (touching counts), in no set order.
    /// `stack` is scratch space, kept by the caller between queries.
    pub(crate) fn search(&self, query: Bounds, stack: &mut Vec<usize>, mut found: impl FnMut(usize)) {
        self.visit(query, 0, stack, |position| found(self.index[position]));
    }

    /// Calls `found` once with every pair of items whose boxes meet (touching counts), in no set
    /// order. Leaves are taken a node (16 items) at a time: one descent finds the nodes of boxes
    /// near a whole node, which is what makes the self-join cheaper than a query per item.
    #[cfg(test)]
    pub(crate) fn pairs(&self, mut found: impl FnMut(usize, usize)) {
        let Some(&nodes_end) = self.level_ends.get(1) else { return };
        self.pairs_of_nodes(self.level_ends[0]..nodes_end, &mut found);
    }

    /// What `keep` makes of every pair of items whose boxes meet (it pushes what it finds of the
    /// pair, if anything, onto the list it is given), in an order that depends only on the boxes. A
    /// large tree shares its leaves' nodes among every core ([`Threads::Auto`]); the result is the same.
    pub(crate) fn collect_pairs<T: Send>(&self, keep: impl Fn(usize, usize, &mut Vec<T>) + Sync) -> Vec<T> {
        use rayon::prelude::*;
        let Some(&nodes_end) = self.level_ends.get(1) else { return Vec::new() };
        let leaves = self.level_ends[0];
        let run = |nodes: std::ops::Range<usize>| {
            let mut out = Vec::new();
            self.pairs_of_nodes(nodes, &mut |a, b| keep(a, b, &mut out));
            out
        };
        if leaves < PARALLEL_ITEMS {
            return run(leaves..nodes_end);
        }
        Threads::Auto.install(|parallel| {
            if !parallel {
                return run(leaves..nodes_end);
            }
            // Many more chunks than threads, so that a crowded part of the map does not hold the rest up.
            let size = (nodes_end - leaves).div_ceil(8 * rayon::current_num_threads()).max(1);
            let starts: Vec<usize> = (leaves..nodes_end).step_by(size).collect();
            let parts: Vec<Vec<T>> =
                starts.into_par_iter().map(|first| run(first..(first + size).min(nodes_end))).collect();
            parts.into_iter().flatten().collect()
        })
    }

    /// The pairs of [`BoxTree::pairs`] whose first item lies in one of the leaves' nodes `nodes`.
    fn pairs_of_nodes(&self, nodes: std::ops::Range<usize>, found: &mut impl FnMut(usize, usize)) {
        let leaves = self.level_ends[0];
        let mut stack = Vec::new();
        let mut near = Vec::new();
        for node in nodes {
            let first = self.index[node];
            let last = (first + NODE).min(leaves);
            for p in first..last {
                for q in p + 1..last {
                    if meets(self.boxes[p], self.boxes[q]) {
                        found(self.index[p], self.index[q]);
                    }
                }
            }
            near.clear();
            self.visit(self.boxes[node], 1, &mut stack, |other| {
                if other > node {
                    near.push(other);
                }
            });
            for &other in &near {
                let (start, end) = (self.index[other], (self.index[other] + NODE).min(leaves));
                for p in first..last {
                    if !meets(self.boxes[p], self.boxes[other]) {
                        continue;
                    }
                    for q in start..end {
                        if meets(self.boxes[p], self.boxes[q]) {
                            found(self.index[p], self.index[q]);
                        }
                    }
                }
            }
        }
    }

    /// Calls `found` with the position of every node of level `stop` (0: the items) whose box
    /// meets `query`.
    fn visit(&self, query: Bounds, stop: usize, stack: &mut Vec<usize>, mut found: impl FnMut(usize)) {
        stack.clear();
        let Some(mut node) = self.boxes.len().checked_sub(1) else { return };
        loop {
            let level = self.level_ends.iter().position(|&end| end > node).unwrap_or(self.level_ends.len() - 1);
            for position in node..(node + NODE).min(self.level_ends[level]) {
                if !meets(self.boxes[position], query) {
                    continue;
                }
                if level == stop {
                    found(position);
                } else {
                    stack.push(self.index[position]);
                }
            }
            match stack.pop() {
                Some(next) => node = next,
                None => return,
            }
        }
    }
}

/// The smallest box holding both.
pub(crate) fn union(a: Bounds, b: Bounds) -> Bounds {
    [a[0].min(b[0]), a[1].min(b[1]), a[2].max(b[2]), a[3].max(b[3])]
}

/// Whether two boxes have a point in common.
pub(crate) fn meets(a: Bounds, b: Bounds) -> bool {
    a[0] <= b[2] && b[0] <= a[2] && a[1] <= b[3] && b[1] <= a[3]
}

/// The index of `(x, y)` (each below 2¹⁶) along the Hilbert curve of order 16, branch-free (the
/// method of Flatbush and of "Fast Hilbert curve generation" by rawrunprotected).
fn hilbert(x: u32, y: u32) -> u32 {
    let mut a = x ^ y;
    let mut b = 0xFFFF ^ a;
    let mut c = 0xFFFF ^ (x | y);
    let mut d = x & (y ^ 0xFFFF);

    let mut aa = a | (b >> 1);
    let mut bb = (a >> 1) ^ a;
    let mut cc = ((c >> 1) ^ (b & (d >> 1))) ^ c;
    let mut dd = ((a & (c >> 1)) ^ (d >> 1)) ^ d;

    a = aa;
    b = bb;
    c = cc;
    d = dd;
    aa = (a & (a >> 2)) ^ (b & (b >> 2));
    bb = (a & (b >> 2)) ^ (b & ((a ^ b) >> 2));
    cc ^= (a & (c >> 2)) ^ (b & (d >> 2));
    dd ^= (b & (c >> 2)) ^ ((a ^ b) & (d >> 2));

    a = aa;
    b = bb;
    c = cc;
    d = dd;
    aa = (a & (a >> 4)) ^ (b & (b >> 4));
    bb = (a & (b >> 4)) ^ (b & ((a ^ b) >> 4));
    cc ^= (a & (c >> 4)) ^ (b & (d >> 4));
    dd ^= (b & (c >> 4)) ^ ((a ^ b) & (d >> 4));

    a = aa;
    b = bb;
    c = cc;
    d = dd;
    cc ^= (a & (c >> 8)) ^ (b & (d >> 8));
    dd ^= (b & (c >> 8)) ^ ((a ^ b) & (d >> 8));

    a = cc ^ (cc >> 1);
    b = dd ^ (dd >> 1);

    let mut i0 = x ^ y;
    let mut i1 = b | (0xFFFF ^ (i0 | a));

    i0 = (i0 | (i0 << 8)) & 0x00FF_00FF;
    i0 = (i0 | (i0 << 4)) & 0x0F0F_0F0F;
    i0 = (i0 | (i0 << 2)) & 0x3333_3333;
    i0 = (i0 | (i0 << 1)) & 0x5555_5555;

    i1 = (i1 | (i1 << 8)) & 0x00FF_00FF;
    i1 = (i1 | (i1 << 4)) & 0x0F0F_0F0F;
    i1 = (i1 | (i1 << 2)) & 0x3333_3333;
    i1 = (i1 | (i1 << 1)) & 0x5555_5555;

    (i1 << 1) | i0
}

/// Sorts `items` (whose order is total: no two equal), on every core when there are many
/// ([`Threads::Auto`]); the result is the same either way.
pub(crate) fn sort_large<T: Ord + Send>(items: &mut [T]) {
    use rayon::prelude::*;
    if items.len() < PARALLEL_ITEMS {
        items.sort_unstable();
        return;
    }
    Threads::Auto.install(|parallel| if parallel { items.par_sort_unstable() } else { items.sort_unstable() });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_search_finds_exactly_the_boxes_that_meet_the_query() {
        let mut random = crate::testing::Lcg(11);
        let mut next = |scale: f64| ((random.next_u64() >> 11) as f64 / (1u64 << 53) as f64) * scale;
        for n in [0, 1, 2, 15, 16, 17, 255, 256, 257, 1000] {
            let items: Vec<Bounds> = (0..n)
                .map(|_| {
                    let (x, y) = (next(100.0), next(100.0));
                    [x, y, x + next(10.0), y + next(10.0)]
                })
                .collect();
            let tree = BoxTree::new(&items);
            let mut stack = Vec::new();
            for _ in 0..50 {
                let (x, y) = (next(110.0) - 5.0, next(110.0) - 5.0);
                let query = [x, y, x + next(20.0), y + next(20.0)];
                let mut found = Vec::new();
                tree.search(query, &mut stack, |k| found.push(k));
                found.sort_unstable();
                let brute: Vec<usize> = (0..n).filter(|&k| meets(items[k], query)).collect();
                assert_eq!(found, brute, "{n} items");
            }
        }
    }

    #[test]
    fn pairs_are_exactly_the_boxes_that_meet_each_once() {
        let mut random = crate::testing::Lcg(5);
        let mut next = |scale: f64| ((random.next_u64() >> 11) as f64 / (1u64 << 53) as f64) * scale;
        for n in [0, 1, 2, 16, 17, 300, 1000, 40_000] {
            let side = if n > 1000 { 2000.0 } else { 100.0 };
            let items: Vec<Bounds> = (0..n)
                .map(|_| {
                    let (x, y) = (next(side), next(side));
                    [x, y, x + next(8.0), y + next(8.0)]
                })
                .collect();
            let mut found = Vec::new();
            BoxTree::new(&items).pairs(|a, b| found.push((a.min(b), a.max(b))));
            let count = found.len();
            let tree = BoxTree::new(&items);
            let collected = tree.collect_pairs(|a, b, out| out.push((a.min(b), a.max(b))));
            assert_eq!(collected, found, "collected pairs (on every core when many) in the order pairs() gives them");
            found.sort_unstable();
            found.dedup();
            assert_eq!(found.len(), count, "a pair twice among {n} items");
            if n > 1000 {
                continue; // all pairs by brute force would take too long; the smaller sizes check it
            }
            let brute: Vec<(usize, usize)> = (0..n)
                .flat_map(|a| (a + 1..n).map(move |b| (a, b)))
                .filter(|&(a, b)| meets(items[a], items[b]))
                .collect();
            assert_eq!(found, brute, "{n} items");
        }
    }

    #[test]
    fn boxes_on_one_point_or_one_line_are_found() {
        // Zero extent in one or both directions: the Hilbert scale degenerates to zero, not NaN.
        for items in [vec![[1.0, 1.0, 1.0, 1.0]; 40], (0..40).map(|k| [k as f64, 2.0, k as f64 + 1.0, 2.0]).collect()] {
            let tree = BoxTree::new(&items);
            let mut found = Vec::new();
            tree.search([1.0, 1.0, 1.0, 2.0], &mut Vec::new(), |k| found.push(k));
            found.sort_unstable();
            let brute: Vec<usize> = (0..items.len()).filter(|&k| meets(items[k], [1.0, 1.0, 1.0, 2.0])).collect();
            assert_eq!(found, brute);
        }
    }

    #[test]
    fn hilbert_visits_neighbouring_cells_in_turn() {
        // Order 16 on the 4×4 corner: consecutive indices are adjacent cells, and all 16 are distinct.
        let mut cells: Vec<(u32, u32, u32)> = (0..4).flat_map(|x| (0..4).map(move |y| (hilbert(x, y), x, y))).collect();
        cells.sort_unstable();
        assert_eq!(cells.iter().map(|c| c.0).collect::<Vec<_>>(), (0..16).collect::<Vec<_>>());
        for pair in cells.windows(2) {
            assert_eq!(pair[0].1.abs_diff(pair[1].1) + pair[0].2.abs_diff(pair[1].2), 1);
        }
    }
}
