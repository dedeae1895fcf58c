//! A sparse direct solver for the policy system M = I - gamma P_pi over the live cells.
//!
//! M couples a live cell only to itself and to the live cells its four moves reach, so its
//! pattern is fixed by the world and only its values change with the policy. The work is
//! split accordingly:
//!
//! - [`Symbolic::new`] (once per world): a fill-reducing order (nested dissection on the
//!   grid, or minimum degree where the live cells form nearly a tree, as in a maze), the
//!   supernodes (each separator, each small leaf block, each chain of nested columns is
//!   eliminated as one dense block), every front's row list (the pattern of L and U including fill), the
//!   child-to-parent index maps and the offsets of every buffer;
//! - [`Numeric::factor`] (once per policy): a multifrontal LU, M = L U with L unit lower,
//!   into buffers allocated once;
//! - [`Numeric::solve`] and [`Numeric::solve_transposed`]: V from M V = r_pi and d from
//!   M^T d = e_start with the same factors.
//!
//! **No pivoting.** M = I - gamma P_pi with P_pi substochastic has a positive diagonal and
//! non-positive off-diagonal entries, and its column sums sum_i M(i, j) = 1 - gamma sum_i
//! P(j -> i) are >= 1 - gamma (the same holds by rows): for gamma < 1 it is strictly
//! diagonally dominant; for gamma = 1 every live cell reaches a terminal (the world refuses
//! any other), so it is an irreducibly dominant, nonsingular M-matrix. Every Schur complement
//! of a nonsingular M-matrix is again one and keeps the dominance, so Gaussian elimination
//! in *any* symmetric order (which is what a fill-reducing permutation P M P^T is) is
//! backward stable without row exchanges, its multipliers are <= 0 and its pivots stay in
//! (0, 1]. That is what lets the pattern, and so every buffer, be fixed before any value is
//! known. A pivot that is nevertheless not clearly positive (a policy that all but never
//! ends with gamma = 1 makes M numerically singular) or not finite is an [`Error`], never a
//! NaN in the answer.
//!
//! **Why a nested-dissection order.** On a k x k grid the band of `linalg::BandLu`
//! costs O(k^4) = O(n^2); eliminating the two halves of the grid before the row (or column)
//! that separates them, recursively, costs O(n^1.5) with O(n log n) fill (George, 1973).
//! Separators are whole grid lines, so walls, terminals and swapped cells only remove
//! unknowns and never break the separation. But a maze is a tree with a few cells on every
//! line: its separators are mostly unconnected cells, eliminated as dense blocks of explicit
//! zeros, while minimum degree eliminates it leaf first with no fill at all (the 100 x 100
//! maze: 20 thousand stored entries instead of 117 thousand, 0.9 ms a solve instead of 1.9).

use std::sync::{Arc, Mutex, OnceLock};

use crate::error::{Error, Result};
use crate::policy::Policy;
use crate::world::{World, N_ACTIONS};

/// Regions of at most this many cells are not split further but eliminated as one dense
/// block: below it the bookkeeping of another level costs more than the dense flops it saves
/// (measured with `examples/bench_solve.rs`).
const LEAF_CELLS: usize = 8;

/// A pivot at or below this is treated as zero. Pivots of M lie in (0, 1] (see the module
/// doc), so this is a relative threshold too; it is the banded solver's.
const MIN_PIVOT: f64 = 1e-14;

/// One supernode: `p` consecutive unknowns eliminated together in a dense
/// front of `m` rows, the pivots first and then the `m - p` later unknowns they update.
#[derive(Debug, Clone)]
struct Node {
    p: usize,
    m: usize,
    /// The front's unknowns (elimination positions) at `rows[rows_at..rows_at + m]`.
    rows_at: usize,
    /// Children (indices into `nodes`) at `children[children_at.0..children_at.1]`.
    children_at: (usize, usize),
    /// Matrix entries assembled here, `entries[entries_at.0..entries_at.1]`.
    entries_at: (usize, usize),
    /// Where this node's update matrix ((m - p)^2 values) sits in the stack.
    stack_at: usize,
    /// Where its p rows of U and p columns of L (p x m each) sit in the factor buffers.
    factor_at: usize,
}

/// The per-world part of the solve: order, supernodes, fronts and buffer sizes.
#[derive(Debug, Clone)]
pub struct Symbolic {
    /// How `cells` was ordered.
    ordering: Ordering,
    /// `cells[k]`: the cell of unknown k in elimination order.
    cells: Vec<usize>,
    /// Supernodes in elimination (post)order: every child comes before its parent.
    nodes: Vec<Node>,
    /// Front row lists, concatenated.
    rows: Vec<usize>,
    /// Child lists, concatenated; `rel[children_at.0 + ...]` is not used: see `rel_at`.
    children: Vec<usize>,
    /// For child list entry i, the child's update rows mapped to the parent's front rows
    /// start at `rel[rel_at[i]..]` (one per update row).
    rel_at: Vec<usize>,
    rel: Vec<usize>,
    /// `(s * 4 + a, offset in the owning front)`: where -gamma pi(a|s) is added.
    entries: Vec<(usize, usize)>,
    /// Largest m * m over the fronts.
    front_len: usize,
    /// Largest m.
    max_m: usize,
    /// Peak of the update-matrix stack.
    stack_len: usize,
    /// Sum of p * m over the nodes.
    factor_len: usize,
}

/// The fill-reducing orders a [`Symbolic`] can use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ordering {
    /// Nested dissection by grid lines: best where the live cells fill the grid (open
    /// fields, rooms), whose separators are short and whose fronts are dense anyway.
    NestedDissection,
    /// Minimum degree on the graph of live cells: best where that graph is nearly a tree
    /// (mazes, corridors), which it eliminates leaf first with almost no fill, where a grid
    /// line would be a separator of many unconnected cells eliminated as one dense block.
    MinimumDegree,
}

impl Symbolic {
    /// Lay out the factorisation of `world` in the cheaper of the two orders. Nested
    /// dissection always; minimum degree as well where the live cells' graph is nearly a
    /// tree (cycle rank at most n / 16), since on a graph with many cycles its explicit
    /// elimination graph grows dense and the analysis alone costs several solves (172 ms on
    /// the 100 x 100 open field, for no faster a step); it is abandoned once its fill passes
    /// nested dissection's.
    pub fn new(world: &World) -> Symbolic {
        let nd = Symbolic::with_ordering(world, Ordering::NestedDissection);
        if cycle_rank(world) * 16 > nd.len() {
            return nd;
        }
        match minimum_degree(world, nd.factor_len) {
            Some((cells, groups)) => {
                let md = Symbolic::layout(world, cells, groups, Ordering::MinimumDegree);
                if md.cost() < nd.cost() {
                    md
                } else {
                    nd
                }
            }
            None => nd,
        }
    }

    /// Lay out the factorisation of `world` in the given order (for tests and benchmarks
    /// that compare the two; [`Symbolic::new`] picks).
    pub fn with_ordering(world: &World, ordering: Ordering) -> Symbolic {
        let (cells, groups) = match ordering {
            Ordering::NestedDissection => {
                let mut b = Builder {
                    world,
                    cells: Vec::new(),
                    groups: Vec::new(),
                };
                b.dissect(0, world.rows(), 0, world.cols());
                (b.cells, b.groups)
            }
            Ordering::MinimumDegree => minimum_degree(world, usize::MAX).unwrap_or_default(),
        };
        Symbolic::layout(world, cells, groups, ordering)
    }

    /// The order this analysis uses.
    pub fn ordering(&self) -> Ordering {
        self.ordering
    }

    /// A model of one step's time in multiply-adds: the factorisation, both solves (two
    /// passes over the factors each) and a fixed cost per front (assembly and bookkeeping,
    /// about that of 40 multiply-adds, from `examples/bench_solve.rs` on mazes and fields).
    fn cost(&self) -> f64 {
        self.factor_flops() + 2.0 * self.factor_entries() as f64 + 40.0 * self.nodes.len() as f64
    }

    /// The fronts, their row lists and buffer offsets for unknowns `cells` (in elimination
    /// order) grouped into supernodes `groups` (in postorder, each group's children first).
    fn layout(
        world: &World,
        cells: Vec<usize>,
        groups: Vec<Group>,
        ordering: Ordering,
    ) -> Symbolic {
        let n_cells = world.n_states();
        let mut pos = vec![usize::MAX; n_cells];
        for (k, &s) in cells.iter().enumerate() {
            pos[s] = k;
        }

        let mut sym = Symbolic {
            ordering,
            cells,
            nodes: Vec::with_capacity(groups.len()),
            rows: Vec::new(),
            children: Vec::new(),
            rel_at: Vec::new(),
            rel: Vec::new(),
            entries: Vec::new(),
            front_len: 0,
            max_m: 0,
            stack_len: 0,
            factor_len: 0,
        };
        // `local[q]`: q's row in the front being built (valid while `mark[q]` is this node).
        let mut local = vec![0usize; sym.cells.len()];
        let mut mark = vec![usize::MAX; sym.cells.len()];
        let mut stack_top = 0;
        for (id, g) in groups.iter().enumerate() {
            let (first, p) = (g.first, g.len);
            let end = first + p;
            // The front: the pivots, then every later unknown a pivot touches or a child's
            // update reaches, in elimination order.
            let mut later = Vec::new();
            for k in first..end {
                mark[k] = id;
                for t in grid_neighbours(world, sym.cells[k]) {
                    let q = pos[t];
                    if q >= end && mark[q] != id {
                        mark[q] = id;
                        later.push(q);
                    }
                }
            }
            for &c in &g.children {
                let child = &sym.nodes[c];
                for &q in &sym.rows[child.rows_at + child.p..child.rows_at + child.m] {
                    if q >= end && mark[q] != id {
                        mark[q] = id;
                        later.push(q);
                    }
                }
            }
            later.sort_unstable();
            let m = p + later.len();
            let rows_at = sym.rows.len();
            sym.rows.extend(first..end);
            sym.rows.extend_from_slice(&later);
            for (i, &q) in sym.rows[rows_at..].iter().enumerate() {
                local[q] = i;
            }
            // Children's update rows, as rows of this front.
            let children_at = (sym.children.len(), sym.children.len() + g.children.len());
            for &c in &g.children {
                let child = &sym.nodes[c];
                sym.children.push(c);
                sym.rel_at.push(sym.rel.len());
                for i in child.p..child.m {
                    let q = sym.rows[child.rows_at + i];
                    sym.rel.push(local[q]);
                }
            }
            // The matrix entries (s, next(s, a)) whose earlier end is a pivot here.
            let entries_start = sym.entries.len();
            for k in first..end {
                let s = sym.cells[k];
                for a in 0..N_ACTIONS {
                    let t = world.next(s, a);
                    // Entries toward an earlier unknown belong to that unknown's node.
                    if world.is_live(t) && pos[t] >= first {
                        sym.entries
                            .push((s * N_ACTIONS + a, local[k] * m + local[pos[t]]));
                    }
                }
                for t in grid_neighbours(world, s) {
                    let q = pos[t];
                    if q >= end {
                        for a in 0..N_ACTIONS {
                            if world.next(t, a) == s {
                                sym.entries
                                    .push((t * N_ACTIONS + a, local[q] * m + local[k]));
                            }
                        }
                    }
                }
            }
            // The update-matrix stack: in postorder a node's children are the top entries.
            if let Some(&c0) = g.children.first() {
                stack_top = sym.nodes[c0].stack_at;
            }
            let b = m - p;
            let stack_at = stack_top;
            stack_top += b * b;
            sym.stack_len = sym.stack_len.max(stack_top);
            sym.front_len = sym.front_len.max(m * m);
            sym.max_m = sym.max_m.max(m);
            let factor_at = sym.factor_len;
            sym.factor_len += p * m;
            sym.nodes.push(Node {
                p,
                m,
                rows_at,
                children_at,
                entries_at: (entries_start, sym.entries.len()),
                stack_at,
                factor_at,
            });
        }
        sym
    }

    /// Number of unknowns (live cells).
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// True for a world without live cells (never built: every world has a live start).
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Multiply-adds of one numeric factorisation (panels and Schur complements).
    pub fn factor_flops(&self) -> f64 {
        self.nodes
            .iter()
            .map(|n| {
                let (p, m) = (n.p as f64, n.m as f64);
                // Pivot k updates (m - k - 1) rows: all columns for the pivot rows, the panel's
                // for the rest; then the (m - p)^2 block takes p per entry.
                let panel: f64 = (0..n.p)
                    .map(|k| {
                        let k = k as f64;
                        (p - k - 1.0) * (m - k - 1.0) + (m - p) * (p - k - 1.0)
                    })
                    .sum();
                panel + (m - p) * (m - p) * p
            })
            .sum()
    }

    /// Number of fronts (supernodes).
    pub fn fronts(&self) -> usize {
        self.nodes.len()
    }

    /// Stored entries of L and U together (the dense blocks of every front), a measure of fill.
    pub fn factor_entries(&self) -> usize {
        2 * self.factor_len
    }
}

/// A supernode before its front is known: `len` unknowns from `first`, and its children.
struct Group {
    first: usize,
    len: usize,
    children: Vec<usize>,
}

struct Builder<'a> {
    world: &'a World,
    cells: Vec<usize>,
    groups: Vec<Group>,
}

impl Builder<'_> {
    /// Order the live cells of rows r0..r1 x cols c0..c1 and return the supernodes that
    /// are roots for this region (several when a separator line holds no live cell).
    fn dissect(&mut self, r0: usize, r1: usize, c0: usize, c1: usize) -> Vec<usize> {
        let (h, w) = (r1 - r0, c1 - c0);
        if h == 0 || w == 0 {
            return Vec::new();
        }
        if h * w <= LEAF_CELLS {
            let first = self.cells.len();
            self.push_live(r0, r1, c0, c1);
            return self.group(first, Vec::new());
        }
        // Cut across the longer side, through its middle line.
        let mut roots;
        let first;
        if h >= w {
            let mid = r0 + h / 2;
            roots = self.dissect(r0, mid, c0, c1);
            roots.extend(self.dissect(mid + 1, r1, c0, c1));
            first = self.cells.len();
            self.push_live(mid, mid + 1, c0, c1);
        } else {
            let mid = c0 + w / 2;
            roots = self.dissect(r0, r1, c0, mid);
            roots.extend(self.dissect(r0, r1, mid + 1, c1));
            first = self.cells.len();
            self.push_live(r0, r1, mid, mid + 1);
        }
        if self.cells.len() == first {
            // No live cell on the line: the halves do not touch, and stay separate trees.
            return roots;
        }
        self.group(first, roots)
    }

    fn push_live(&mut self, r0: usize, r1: usize, c0: usize, c1: usize) {
        let cols = self.world.cols();
        for r in r0..r1 {
            for c in c0..c1 {
                let s = r * cols + c;
                if self.world.is_live(s) {
                    self.cells.push(s);
                }
            }
        }
    }

    /// The cells pushed since `first` as one supernode over `children`, if there are any.
    fn group(&mut self, first: usize, children: Vec<usize>) -> Vec<usize> {
        let len = self.cells.len() - first;
        if len == 0 {
            return children;
        }
        self.groups.push(Group {
            first,
            len,
            children,
        });
        vec![self.groups.len() - 1]
    }
}

/// The cycle rank of the live cells' grid graph: edges - vertices + components (0 for a
/// forest, about n for an open field).
fn cycle_rank(world: &World) -> usize {
    let n = world.n_states();
    let mut root: Vec<usize> = (0..n).collect();
    fn find(root: &mut [usize], mut x: usize) -> usize {
        while root[x] != x {
            root[x] = root[root[x]];
            x = root[x];
        }
        x
    }
    let (mut edges, mut merges) = (0, 0);
    for s in (0..n).filter(|&s| world.is_live(s)) {
        for t in grid_neighbours(world, s).filter(|&t| t > s) {
            edges += 1;
            let (a, b) = (find(&mut root, s), find(&mut root, t));
            if a != b {
                root[a] = b;
                merges += 1;
            }
        }
    }
    // components = vertices - merges, so edges - vertices + components = edges - merges.
    edges - merges
}

/// A minimum-degree order of the live cells, postordered and grouped into fundamental
/// supernodes; `None` once the factor's entries (sum of front sizes m) pass `budget`.
///
/// Exact minimum degree on the explicit elimination graph: eliminating v joins its
/// remaining neighbours into a clique, whose edges are the fill. Ties go to the lower cell,
/// so the order is a function of the world alone (the same natively and in wasm). The
/// elimination tree (parent of v: the first of its neighbours at elimination to go) is
/// then postordered, which keeps the fill and lets every front find its children's update
/// matrices on top of the stack; a chain v -> parent whose patterns nest (|struct v| =
/// |struct parent| + 1, parent with no other child) becomes one supernode.
fn minimum_degree(world: &World, budget: usize) -> Option<(Vec<usize>, Vec<Group>)> {
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;

    let live: Vec<usize> = (0..world.n_states())
        .filter(|&s| world.is_live(s))
        .collect();
    let n = live.len();
    let mut id = vec![usize::MAX; world.n_states()];
    for (i, &s) in live.iter().enumerate() {
        id[s] = i;
    }
    let mut adj: Vec<Vec<usize>> = live
        .iter()
        .map(|&s| grid_neighbours(world, s).map(|t| id[t]).collect())
        .collect();
    let mut gone = vec![false; n];
    let mut stamp = vec![usize::MAX; n];
    let mut heap: BinaryHeap<Reverse<(usize, usize)>> =
        (0..n).map(|v| Reverse((adj[v].len(), v))).collect();
    // In elimination order: the vertex and its pattern (later neighbours) at that moment.
    let mut order = Vec::with_capacity(n);
    let mut pattern_at = Vec::with_capacity(n + 1);
    let mut patterns: Vec<usize> = Vec::new();
    let mut entries = 0usize;
    while let Some(Reverse((deg, v))) = heap.pop() {
        if gone[v] || deg != adj[v].len() {
            continue; // a stale entry: v went, or its degree changed since
        }
        gone[v] = true;
        let nb = std::mem::take(&mut adj[v]);
        entries += nb.len() + 1;
        if entries > budget {
            return None;
        }
        order.push(v);
        pattern_at.push(patterns.len());
        patterns.extend_from_slice(&nb);
        for &u in &nb {
            let au = &mut adj[u];
            au.retain(|&w| w != v);
            for &w in au.iter() {
                stamp[w] = u;
            }
            stamp[u] = u;
            for &w in &nb {
                if stamp[w] != u {
                    stamp[w] = u;
                    au.push(w);
                }
            }
            heap.push(Reverse((au.len(), u)));
        }
    }
    pattern_at.push(patterns.len());

    // The elimination tree over positions in `order`.
    let mut pos = vec![0usize; n];
    for (k, &v) in order.iter().enumerate() {
        pos[v] = k;
    }
    let count = |k: usize| pattern_at[k + 1] - pattern_at[k] + 1;
    let parent: Vec<Option<usize>> = (0..n)
        .map(|k| {
            patterns[pattern_at[k]..pattern_at[k + 1]]
                .iter()
                .map(|&u| pos[u])
                .min()
        })
        .collect();
    let mut kids: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (k, up) in parent.iter().enumerate() {
        if let Some(p) = *up {
            kids[p].push(k); // ascending, since k ascends
        }
    }
    // Postorder, roots and children in elimination order (iterative, no deep recursion).
    let mut post = Vec::with_capacity(n);
    let mut stack: Vec<(usize, usize)> = Vec::new();
    for root in (0..n).filter(|&k| parent[k].is_none()) {
        stack.push((root, 0));
        while let Some(top) = stack.last_mut() {
            let (k, next) = *top;
            if next < kids[k].len() {
                top.1 += 1;
                stack.push((kids[k][next], 0));
            } else {
                post.push(k);
                stack.pop();
            }
        }
    }
    // Fundamental supernodes over the postorder: k joins the group of the node just before
    // it when that node is its only child and their patterns nest.
    let mut cells = Vec::with_capacity(n);
    let mut groups: Vec<Group> = Vec::new();
    let mut group_of = vec![0usize; n];
    for (j, &k) in post.iter().enumerate() {
        cells.push(live[order[k]]);
        let joins = j > 0 && {
            let prev = post[j - 1];
            kids[k].len() == 1 && kids[k][0] == prev && count(prev) == count(k) + 1
        };
        if joins {
            let g = group_of[post[j - 1]];
            groups[g].len += 1;
            group_of[k] = g;
        } else {
            let mut children: Vec<usize> = kids[k].iter().map(|&c| group_of[c]).collect();
            children.sort_unstable();
            groups.push(Group {
                first: j,
                len: 1,
                children,
            });
            group_of[k] = groups.len() - 1;
        }
    }
    Some((cells, groups))
}

/// The live cells next to `s` on the grid (a superset of where its moves lead and of the
/// live cells whose moves lead to it: a swapped cell only relabels its moves).
fn grid_neighbours(world: &World, s: usize) -> impl Iterator<Item = usize> + '_ {
    let (rows, cols) = (world.rows(), world.cols());
    let (r, c) = (s / cols, s % cols);
    [
        (r > 0).then(|| s - cols),
        (c + 1 < cols).then(|| s + 1),
        (r + 1 < rows).then(|| s + cols),
        (c > 0).then(|| s - 1),
    ]
    .into_iter()
    .flatten()
    .filter(move |&t| world.is_live(t))
}

/// The per-policy part: the factors and the work space, allocated once for a [`Symbolic`].
#[derive(Debug, Clone)]
pub struct Numeric {
    /// One dense front at a time (row-major m x m).
    front: Vec<f64>,
    /// Update matrices waiting for their parent.
    stack: Vec<f64>,
    /// Per node, p rows of U (row k: the front's columns 0..m, U(k, k) at k).
    u: Vec<f64>,
    /// Per node, p columns of L stored as rows (row k: front rows 0..m, below-diagonal used).
    l: Vec<f64>,
    /// A right-hand side in elimination order.
    x: Vec<f64>,
    /// One front's entries of it, gathered.
    w: Vec<f64>,
}

impl Numeric {
    /// Buffers for the factors of a system with this symbolic structure.
    pub fn new(sym: &Symbolic) -> Numeric {
        Numeric {
            front: vec![0.0; sym.front_len],
            stack: vec![0.0; sym.stack_len],
            u: vec![0.0; sym.factor_len],
            l: vec![0.0; sym.factor_len],
            x: vec![0.0; sym.len()],
            w: vec![0.0; sym.max_m],
        }
    }

    /// Factor M = I - gamma P_pi = L U (in the symbolic order), no allocation.
    ///
    /// Per supernode: assemble M's entries and the children's update matrices into the
    /// front, eliminate its p pivots (dense, no pivoting), keep the p rows of U and columns of
    /// L, and leave the Schur complement on the stack for the parent.
    pub fn factor(&mut self, sym: &Symbolic, gamma: f64, policy: &Policy) -> Result<()> {
        let probs = policy.probs();
        for node in &sym.nodes {
            let (p, m) = (node.p, node.m);
            let f = &mut self.front[..m * m];
            f.fill(0.0);
            for k in 0..p {
                f[k * m + k] = 1.0;
            }
            for &(sa, off) in &sym.entries[node.entries_at.0..node.entries_at.1] {
                f[off] -= gamma * probs[sa];
            }
            for ci in node.children_at.0..node.children_at.1 {
                let child = &sym.nodes[sym.children[ci]];
                let b = child.m - child.p;
                if b == 0 {
                    continue;
                }
                let rel = &sym.rel[sym.rel_at[ci]..sym.rel_at[ci] + b];
                let upd = &self.stack[child.stack_at..child.stack_at + b * b];
                for (row, &ri) in upd.chunks_exact(b).zip(rel) {
                    let dst = &mut f[ri * m..ri * m + m];
                    for (&x, &cj) in row.iter().zip(rel) {
                        dst[cj] += x;
                    }
                }
            }
            factor_front(f, m, p)?;
            let at = node.factor_at;
            self.u[at..at + p * m].copy_from_slice(&f[..p * m]);
            for k in 0..p {
                let lk = &mut self.l[at + k * m..at + (k + 1) * m];
                for (i, x) in lk.iter_mut().enumerate().skip(k + 1) {
                    *x = f[i * m + k];
                }
            }
            let b = m - p;
            let upd = &mut self.stack[node.stack_at..node.stack_at + b * b];
            for (r, dst) in upd.chunks_exact_mut(b.max(1)).take(b).enumerate() {
                dst.copy_from_slice(&f[(p + r) * m + p..(p + r + 1) * m]);
            }
        }
        Ok(())
    }

    /// Solve M x = b with the factors; `b` and `x` are indexed by cell, `b` is read at the
    /// live cells only and `x` written at them only.
    ///
    /// Node by node, the front's entries are gathered into a dense vector, solved against
    /// the node's dense rows of L or U, and scattered back.
    pub fn solve(&mut self, sym: &Symbolic, b: &[f64], x: &mut [f64]) {
        let Numeric { u, l, x: y, w, .. } = self;
        for (yi, &s) in y.iter_mut().zip(&sym.cells) {
            *yi = b[s];
        }
        // L y = b: each pivot's value, once final, is pushed down its column of L.
        for node in &sym.nodes {
            let (m, at) = (node.m, node.factor_at);
            let rows = &sym.rows[node.rows_at..node.rows_at + m];
            let w = gather(w, y, rows);
            for k in 0..node.p {
                let wk = w[k];
                if wk != 0.0 {
                    axpy(
                        &mut w[k + 1..],
                        wk,
                        &l[at + k * m + k + 1..at + (k + 1) * m],
                    );
                }
            }
            scatter(w, y, rows);
        }
        // U x = y: each pivot from its row of U and the later values.
        for node in sym.nodes.iter().rev() {
            let (m, at) = (node.m, node.factor_at);
            let rows = &sym.rows[node.rows_at..node.rows_at + m];
            let w = gather(w, y, rows);
            for k in (0..node.p).rev() {
                let uk = &u[at + k * m..at + (k + 1) * m];
                w[k] = (w[k] - dot(&uk[k + 1..], &w[k + 1..])) / uk[k];
            }
            scatter(&w[..node.p], y, &rows[..node.p]);
        }
        for (&yi, &s) in y.iter().zip(&sym.cells) {
            x[s] = yi;
        }
    }

    /// Solve M^T x = b with the same factors (U^T z = b, then L^T x = z); indexed as
    /// [`Numeric::solve`].
    pub fn solve_transposed(&mut self, sym: &Symbolic, b: &[f64], x: &mut [f64]) {
        let Numeric { u, l, x: y, w, .. } = self;
        for (yi, &s) in y.iter_mut().zip(&sym.cells) {
            *yi = b[s];
        }
        // U^T z = b: z(k) is final once divided, then pushed along row k of U.
        for node in &sym.nodes {
            let (m, at) = (node.m, node.factor_at);
            let rows = &sym.rows[node.rows_at..node.rows_at + m];
            let w = gather(w, y, rows);
            for k in 0..node.p {
                let uk = &u[at + k * m..at + (k + 1) * m];
                let zk = w[k] / uk[k];
                w[k] = zk;
                if zk != 0.0 {
                    axpy(&mut w[k + 1..], zk, &uk[k + 1..]);
                }
            }
            scatter(w, y, rows);
        }
        // L^T x = z: each pivot from its column of L and the later values.
        for node in sym.nodes.iter().rev() {
            let (m, at) = (node.m, node.factor_at);
            let rows = &sym.rows[node.rows_at..node.rows_at + m];
            let w = gather(w, y, rows);
            for k in (0..node.p).rev() {
                let lk = &l[at + k * m + k + 1..at + (k + 1) * m];
                w[k] -= dot(lk, &w[k + 1..]);
            }
            scatter(&w[..node.p], y, &rows[..node.p]);
        }
        for (&yi, &s) in y.iter().zip(&sym.cells) {
            x[s] = yi;
        }
    }
}

/// `y[rows[i]]` for every i, into the front of the work vector `w`.
fn gather<'w>(w: &'w mut [f64], y: &[f64], rows: &[usize]) -> &'w mut [f64] {
    let w = &mut w[..rows.len()];
    for (wi, &q) in w.iter_mut().zip(rows) {
        *wi = y[q];
    }
    w
}

/// `y[rows[i]] = w[i]` for every i.
fn scatter(w: &[f64], y: &mut [f64], rows: &[usize]) {
    for (&wi, &q) in w.iter().zip(rows) {
        y[q] = wi;
    }
}

/// Pivot columns eliminated per block of [`factor_front`]: wide enough that the trailing
/// update is a matrix product (each entry loaded once per block, not once per pivot),
/// narrow enough that the panel stays in the first-level cache.
const BLOCK: usize = 16;

/// Eliminate the first `p` of the `m` unknowns of a dense row-major front `f` in place:
/// afterwards rows 0..p hold U (diagonal included), columns 0..p below the diagonal hold L,
/// and the trailing (m - p) x (m - p) block is the Schur complement F22 - L21 U12.
///
/// Blocked right-looking LU: per block of pivots, the panel (its columns, all rows below),
/// then its rows of U, then one matrix product for everything to the right and below. Each
/// entry is still computed as x - l_0 u_0 - l_1 u_1 - ... in pivot order, so the result is
/// bit for bit that of the plain rank-1 loop, however the loops are blocked.
///
/// A pivot that is not finite is `NonFinite`; one at or below `MIN_PIVOT` (zero, negative,
/// or too small to divide by) is `Singular`.
#[inline(never)]
fn factor_front(f: &mut [f64], m: usize, p: usize) -> Result<()> {
    let mut k0 = 0;
    while k0 < p {
        let k1 = (k0 + BLOCK).min(p);
        // The panel: columns k0..k1 of rows k0..m, right-looking within those columns.
        for k in k0..k1 {
            let piv = f[k * m + k];
            if !piv.is_finite() {
                return Err(Error::NonFinite("a pivot of the sparse exact solve"));
            }
            if piv <= MIN_PIVOT {
                return Err(Error::Singular);
            }
            let (top, below) = f.split_at_mut((k + 1) * m);
            let u = &top[k * m + k + 1..k * m + k1];
            for row in below.chunks_exact_mut(m) {
                let l = row[k] / piv;
                row[k] = l;
                for (x, &uj) in row[k + 1..k1].iter_mut().zip(u) {
                    *x -= l * uj;
                }
            }
        }
        if k1 < m {
            // Rows k0..k1 of U right of the panel: U12 = L11^-1 F12, row by row.
            for r in k0 + 1..k1 {
                let (done, rest) = f.split_at_mut(r * m);
                let row = &mut rest[..m];
                for t in k0..r {
                    let l = row[t];
                    let ut = &done[t * m + k1..t * m + m];
                    for (x, &u) in row[k1..].iter_mut().zip(ut) {
                        *x -= l * u;
                    }
                }
            }
            // Everything below and right: F22 -= L21 U12.
            let (top, below) = f.split_at_mut(k1 * m);
            product_update(&top[k0 * m..], below, m, k1 - k0, k0, k1);
        }
        k0 = k1;
    }
    Ok(())
}

/// `below[i][j] -= sum_t below[i][c0 + t] * top[t][j]` for every row of `below` and
/// columns j in `j0..m`, t over `0..nk`; both row-major with row length m.
///
/// Register-blocked two rows by eight columns with t innermost, so each entry takes its
/// products one after another in t order, as the rank-1 loop would (the same rounding,
/// natively and in wasm).
#[inline(never)]
fn product_update(top: &[f64], below: &mut [f64], m: usize, nk: usize, c0: usize, j0: usize) {
    const C: usize = 8;
    let top = &top[..nk * m];
    let mut pairs = below.chunks_exact_mut(2 * m);
    for pair in &mut pairs {
        let (r0, r1) = pair.split_at_mut(m);
        let (l0, y0) = r0.split_at_mut(j0);
        let (l1, y1) = r1.split_at_mut(j0);
        let (l0, l1) = (&l0[c0..c0 + nk], &l1[c0..c0 + nk]);
        let mut blocks0 = y0.chunks_exact_mut(C);
        let mut blocks1 = y1.chunks_exact_mut(C);
        let mut j = j0;
        for (b0, b1) in (&mut blocks0).zip(&mut blocks1) {
            let mut a0 = [0.0; C];
            let mut a1 = [0.0; C];
            a0.copy_from_slice(b0);
            a1.copy_from_slice(b1);
            for ((&x0, &x1), ut) in l0.iter().zip(l1).zip(top.chunks_exact(m)) {
                let u = &ut[j..j + C];
                for t in 0..C {
                    a0[t] -= x0 * u[t];
                    a1[t] -= x1 * u[t];
                }
            }
            b0.copy_from_slice(&a0);
            b1.copy_from_slice(&a1);
            j += C;
        }
        let (e0, e1) = (blocks0.into_remainder(), blocks1.into_remainder());
        for (jj, (z0, z1)) in e0.iter_mut().zip(e1).enumerate() {
            for ((&x0, &x1), ut) in l0.iter().zip(l1).zip(top.chunks_exact(m)) {
                *z0 -= x0 * ut[j + jj];
                *z1 -= x1 * ut[j + jj];
            }
        }
    }
    let r = pairs.into_remainder();
    if !r.is_empty() {
        let (l, rest) = r.split_at_mut(j0);
        let l = &l[c0..c0 + nk];
        for (jj, y) in rest.iter_mut().enumerate() {
            for (&x, ut) in l.iter().zip(top.chunks_exact(m)) {
                *y -= x * ut[j0 + jj];
            }
        }
    }
}

/// sum_i a_i b_i in four interleaved partial sums (lanes i mod 4, then (s0 + s1) + (s2 +
/// s3)): independent additions instead of one chain, in a fixed order on every target.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut s = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for t in 0..4 {
            s[t] += x[t] * y[t];
        }
    }
    for (t, (x, y)) in ra.iter().zip(rb).enumerate() {
        s[t] += x * y;
    }
    (s[0] + s[1]) + (s[2] + s[3])
}

/// y -= x a, elementwise.
fn axpy(y: &mut [f64], a: f64, x: &[f64]) {
    for (yi, &xi) in y.iter_mut().zip(x) {
        *yi -= a * xi;
    }
}

/// The sparse solver's state for one [`World`], kept in its slot ([`cache`]): the symbolic
/// analysis, built on the first sparse solve (a world that is only validated, or solved by
/// the band, never pays for it), and the numeric buffers, reused from step to step. A
/// world's clones share it; a solve that finds the buffers in use takes fresh ones.
#[derive(Default)]
pub(crate) struct Cache {
    symbolic: OnceLock<Arc<Symbolic>>,
    numeric: Mutex<Option<Numeric>>,
}

/// The sparse solver's state for `world`, made on first use.
pub(crate) fn cache(world: &World) -> &Cache {
    let slot = world
        .solver_slot()
        .0
        .get_or_init(|| Arc::new(Cache::default()));
    // Only this module fills the slot, always with a Cache.
    slot.downcast_ref::<Cache>()
        .unwrap_or_else(|| unreachable!("the solver slot holds a sparse::Cache"))
}

impl Cache {
    /// V (M V = r) and d (M^T d = e) by the sparse LU, into `v` and `d` (indexed by cell;
    /// `r` and `e` too). Reuses the buffers when no other thread holds them, else uses fresh
    /// ones, so a world shared across threads still answers (and the same numbers).
    pub(crate) fn solve(
        &self,
        world: &World,
        policy: &Policy,
        r: &[f64],
        e: &[f64],
        v: &mut [f64],
        d: &mut [f64],
    ) -> Result<()> {
        let sym = self.symbolic.get_or_init(|| Arc::new(Symbolic::new(world)));
        let mut run = |num: &mut Numeric| -> Result<()> {
            num.factor(sym, world.gamma(), policy)?;
            num.solve(sym, r, v);
            num.solve_transposed(sym, e, d);
            Ok(())
        };
        match self.numeric.try_lock() {
            Ok(mut slot) => run(slot.get_or_insert_with(|| Numeric::new(sym))),
            Err(_) => run(&mut Numeric::new(sym)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A dense front with pivots 0..p, from rows.
    fn front(rows: &[&[f64]]) -> Vec<f64> {
        rows.iter().flat_map(|r| r.iter().copied()).collect()
    }

    #[test]
    fn zero_negative_and_non_finite_pivots_are_errors() {
        // The second pivot is 1 - 1 * 1 = 0 exactly.
        let mut f = front(&[&[1.0, 1.0], &[1.0, 1.0]]);
        assert_eq!(factor_front(&mut f, 2, 2), Err(Error::Singular));
        // The second pivot is 1 - 2 * 1 = -1.
        let mut f = front(&[&[1.0, 1.0], &[2.0, 1.0]]);
        assert_eq!(factor_front(&mut f, 2, 2), Err(Error::Singular));
        let mut f = front(&[&[f64::NAN, 0.0], &[0.0, 1.0]]);
        assert!(matches!(
            factor_front(&mut f, 2, 2),
            Err(Error::NonFinite(_))
        ));
        let mut f = front(&[&[f64::INFINITY]]);
        assert!(matches!(
            factor_front(&mut f, 1, 1),
            Err(Error::NonFinite(_))
        ));
        // A tiny positive pivot is as unusable as zero.
        let mut f = front(&[&[1e-15]]);
        assert_eq!(factor_front(&mut f, 1, 1), Err(Error::Singular));
    }

    #[test]
    fn partial_factor_matches_the_rank_one_loop() {
        // A 7 x 7 M-matrix-like front, 3 pivots: the blocked Schur update must give the bits
        // of the plain right-looking elimination.
        let m = 7;
        let p = 3;
        let mut f = vec![0.0; m * m];
        for i in 0..m {
            for j in 0..m {
                f[i * m + j] = if i == j {
                    1.0
                } else {
                    -0.1 * (((i * 7 + j * 3) % 5) as f64 + 1.0) / 5.0
                };
            }
        }
        let mut naive = f.clone();
        for k in 0..p {
            for i in k + 1..m {
                let l = naive[i * m + k] / naive[k * m + k];
                naive[i * m + k] = l;
                for j in k + 1..m {
                    naive[i * m + j] -= l * naive[k * m + j];
                }
            }
        }
        factor_front(&mut f, m, p).unwrap();
        assert_eq!(f, naive);
    }
}
