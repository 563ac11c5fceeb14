//! A* over a roadmap graph, deterministic: the open list is ordered by (f, node index).

use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Open-list entry; `BinaryHeap` is a max-heap, so the order is reversed.
#[derive(Clone, Copy)]
struct Open {
    f: f64,
    node: u32,
}

impl PartialEq for Open {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Open {
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f).then(o.node.cmp(&self.node))
    }
}

/// Shortest path from `start` to any node with `is_goal`, over `neighbors(n, push)` which
/// reports `(next, edge length)` for each usable edge, guided by the consistent heuristic `h`.
/// Returns the node sequence, start first.
pub(crate) fn astar(
    n: usize,
    start: usize,
    is_goal: impl Fn(usize) -> bool,
    h: impl Fn(usize) -> f64,
    mut neighbors: impl FnMut(usize, &mut dyn FnMut(usize, f64)),
) -> Option<Vec<usize>> {
    let mut g = vec![f64::INFINITY; n];
    let mut came = vec![u32::MAX; n];
    let mut closed = vec![false; n];
    let mut open = BinaryHeap::new();
    g[start] = 0.0;
    open.push(Open { f: h(start), node: start as u32 });
    while let Some(Open { node, .. }) = open.pop() {
        let u = node as usize;
        if closed[u] {
            continue;
        }
        if is_goal(u) {
            let mut path = vec![u];
            let mut x = u;
            while came[x] != u32::MAX {
                x = came[x] as usize;
                path.push(x);
            }
            path.reverse();
            return Some(path);
        }
        closed[u] = true;
        let gu = g[u];
        neighbors(u, &mut |v, len| {
            let alt = gu + len;
            if !closed[v] && alt < g[v] {
                g[v] = alt;
                came[v] = u as u32;
                open.push(Open { f: alt + h(v), node: v as u32 });
            }
        });
    }
    None
}
