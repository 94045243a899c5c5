//! The sweep line's status for the monotone decomposition: the polygon edges the line crosses,
//! ordered left to right, in a treap (a binary search tree balanced by random priorities, here
//! from a fixed seed so a face always triangulates the same way).
//!
//! Its order comes from geometry, which a hostile face (self-intersecting, degenerate) can make
//! inconsistent. So nothing here relies on it for termination: inserting and querying descend
//! one level per comparison, and removal finds its node through the edge's handle and rotates it
//! down by priority alone. An inconsistent order gives wrong neighbours, never a hang or a panic.

const NIL: u32 = u32::MAX;

#[derive(Debug, Clone, Copy)]
struct Node {
    edge: u32,
    priority: u32,
    parent: u32,
    children: [u32; 2],
}

/// Edges crossing the sweep line, left to right.
#[derive(Debug)]
pub(super) struct Status {
    nodes: Vec<Node>,
    root: u32,
    /// The node of each edge in the tree (`NIL` when it is not).
    node_of: Vec<u32>,
    /// Free slots of removed nodes.
    free: Vec<u32>,
    seed: u32,
}

impl Status {
    /// An empty status for a polygon of `edges` edges.
    pub fn new(edges: usize) -> Self {
        Status { nodes: Vec::new(), root: NIL, node_of: vec![NIL; edges], free: Vec::new(), seed: 0x9E37_79B9 }
    }

    /// Inserts `edge`, placed by `left_of(other)`: whether `other` lies left of it. An edge
    /// already in is left as it is.
    pub fn insert(&mut self, edge: usize, left_of: impl Fn(usize) -> bool) {
        if self.node_of.get(edge).is_none_or(|&n| n != NIL) {
            return;
        }
        // xorshift32: cheap, deterministic priorities.
        self.seed ^= self.seed << 13;
        self.seed ^= self.seed >> 17;
        self.seed ^= self.seed << 5;
        let node = Node { edge: edge as u32, priority: self.seed, parent: NIL, children: [NIL; 2] };
        let id = match self.free.pop() {
            Some(id) => {
                self.nodes[id as usize] = node;
                id
            }
            None => {
                self.nodes.push(node);
                (self.nodes.len() - 1) as u32
            }
        };
        self.node_of[edge] = id;
        // Down to a leaf: right of every edge left of it.
        let (mut parent, mut side) = (NIL, 0);
        let mut at = self.root;
        while at != NIL {
            parent = at;
            side = usize::from(left_of(self.nodes[at as usize].edge as usize));
            at = self.nodes[at as usize].children[side];
        }
        self.nodes[id as usize].parent = parent;
        if parent == NIL {
            self.root = id;
        } else {
            self.nodes[parent as usize].children[side] = id;
        }
        // Up while its priority beats its parent's.
        while let Some(p) = self.parent(id)
            && self.nodes[p as usize].priority < self.nodes[id as usize].priority
        {
            self.rotate_up(id);
        }
    }

    /// Removes `edge` when it is in.
    pub fn remove(&mut self, edge: usize) {
        let Some(&id) = self.node_of.get(edge).filter(|&&n| n != NIL) else { return };
        // Down by rotations (the child of higher priority comes up) until it is a leaf.
        loop {
            let [l, r] = self.nodes[id as usize].children;
            let child = match (l, r) {
                (NIL, NIL) => break,
                (c, NIL) | (NIL, c) => c,
                (l, r) => {
                    if self.nodes[l as usize].priority > self.nodes[r as usize].priority {
                        l
                    } else {
                        r
                    }
                }
            };
            self.rotate_up(child);
        }
        match self.parent(id) {
            None => self.root = NIL,
            Some(p) => {
                let side = usize::from(self.nodes[p as usize].children[1] == id);
                self.nodes[p as usize].children[side] = NIL;
            }
        }
        self.node_of[edge] = NIL;
        self.free.push(id);
    }

    /// The rightmost edge for which `left(edge)` holds (the edge directly left of a point, when
    /// `left` says whether an edge passes left of it).
    pub fn rightmost_left(&self, left: impl Fn(usize) -> bool) -> Option<usize> {
        let (mut best, mut at) = (None, self.root);
        while at != NIL {
            let node = &self.nodes[at as usize];
            if left(node.edge as usize) {
                best = Some(node.edge as usize);
                at = node.children[1];
            } else {
                at = node.children[0];
            }
        }
        best
    }

    fn parent(&self, id: u32) -> Option<u32> {
        let p = self.nodes[id as usize].parent;
        (p != NIL).then_some(p)
    }

    /// Rotates `id` above its parent, keeping the in-order sequence.
    fn rotate_up(&mut self, id: u32) {
        let Some(p) = self.parent(id) else { return };
        let side = usize::from(self.nodes[p as usize].children[1] == id);
        let inner = self.nodes[id as usize].children[1 - side];
        let grand = self.nodes[p as usize].parent;
        self.nodes[p as usize].children[side] = inner;
        if inner != NIL {
            self.nodes[inner as usize].parent = p;
        }
        self.nodes[id as usize].children[1 - side] = p;
        self.nodes[p as usize].parent = id;
        self.nodes[id as usize].parent = grand;
        if grand == NIL {
            self.root = id;
        } else {
            let g = &mut self.nodes[grand as usize];
            let gside = usize::from(g.children[1] == p);
            g.children[gside] = id;
        }
    }

    /// The edges in order, left to right (tests).
    #[cfg(test)]
    fn in_order(&self) -> Vec<usize> {
        let (mut out, mut stack, mut at) = (Vec::new(), Vec::new(), self.root);
        while at != NIL || !stack.is_empty() {
            while at != NIL {
                stack.push(at);
                at = self.nodes[at as usize].children[0];
            }
            if let Some(n) = stack.pop() {
                out.push(self.nodes[n as usize].edge as usize);
                at = self.nodes[n as usize].children[1];
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_keep_their_order_through_inserts_and_removals() {
        // "Edges" are numbers placed by value; removals take every third.
        let order: Vec<usize> = (0..500).map(|i| (i * 7919) % 500).collect();
        let mut status = Status::new(500);
        for &e in &order {
            status.insert(e, |other| other < e);
        }
        assert_eq!(status.in_order(), (0..500).collect::<Vec<_>>());
        for e in (0..500).step_by(3) {
            status.remove(e);
        }
        status.remove(3); // already gone: nothing happens
        let kept: Vec<usize> = (0..500).filter(|e| e % 3 != 0).collect();
        assert_eq!(status.in_order(), kept);
        assert_eq!(status.rightmost_left(|e| e < 250), Some(248), "249 was removed");
        assert_eq!(status.rightmost_left(|e| e < 1), None);
    }

    #[test]
    fn an_inconsistent_order_still_ends() {
        // A comparison that contradicts itself (as crossing edges do): every call still ends,
        // and removal by handle still empties the tree.
        let mut status = Status::new(1000);
        for e in 0..1000 {
            status.insert(e, |other| (other * 31 + e * 17) % 3 == 0);
        }
        assert_eq!(status.in_order().len(), 1000);
        let _ = status.rightmost_left(|e| e % 2 == 0);
        for e in (0..1000).rev() {
            status.remove(e);
        }
        assert!(status.in_order().is_empty());
    }
}
