//! Checks that a triangle mesh is a closed, consistently oriented 2-manifold.

use std::collections::HashMap;

/// What [`check_topology`] found.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Topology {
    /// Vertices used by at least one triangle.
    pub vertices: usize,
    /// Undirected edges.
    pub edges: usize,
    /// Triangles.
    pub triangles: usize,
    /// Edges with one triangle: holes or cracks.
    pub boundary_edges: usize,
    /// Edges with more than two triangles.
    pub non_manifold_edges: usize,
    /// Edges whose two triangles run along it the same way (inconsistent winding).
    pub misoriented_edges: usize,
    /// Vertices whose triangles do not form one closed fan (pinch points).
    pub non_manifold_vertices: usize,
    /// Triangles that repeat a vertex.
    pub degenerate_triangles: usize,
    /// Connected components.
    pub components: usize,
}

impl Topology {
    /// Closed, manifold, consistently oriented, one piece.
    pub fn is_watertight_manifold(&self) -> bool {
        self.boundary_edges == 0
            && self.non_manifold_edges == 0
            && self.misoriented_edges == 0
            && self.non_manifold_vertices == 0
            && self.degenerate_triangles == 0
            && self.components == 1
    }

    /// V − E + F: 2 for a closed surface of genus 0.
    pub fn euler_characteristic(&self) -> i64 {
        self.vertices as i64 - self.edges as i64 + self.triangles as i64
    }
}

/// Counts the defects of the mesh `indices` (three per triangle) over `vertex_count` vertices.
pub fn check_topology(indices: &[u32], vertex_count: usize) -> Topology {
    let mut t = Topology {
        triangles: indices.len() / 3,
        ..Default::default()
    };
    // Directed edge (a, b) → how many triangles run a → b.
    let mut directed: HashMap<(u32, u32), u32> = HashMap::new();
    let mut used = vec![false; vertex_count];
    let mut fans: Vec<Vec<(u32, u32)>> = vec![Vec::new(); vertex_count];
    for tri in indices.chunks_exact(3) {
        let [a, b, c] = [tri[0], tri[1], tri[2]];
        if a == b || b == c || c == a || [a, b, c].iter().any(|&v| v as usize >= vertex_count) {
            t.degenerate_triangles += 1;
            continue;
        }
        for (u, v, w) in [(a, b, c), (b, c, a), (c, a, b)] {
            *directed.entry((u, v)).or_default() += 1;
            used[u as usize] = true;
            // Around u, this triangle links v to w.
            fans[u as usize].push((v, w));
        }
    }
    t.vertices = used.iter().filter(|&&u| u).count();
    let mut undirected: HashMap<(u32, u32), (u32, u32)> = HashMap::new();
    for (&(a, b), &n) in &directed {
        let e = undirected.entry((a.min(b), a.max(b))).or_default();
        if a < b {
            e.0 += n;
        } else {
            e.1 += n;
        }
    }
    t.edges = undirected.len();
    for &(forward, backward) in undirected.values() {
        match forward + backward {
            1 => t.boundary_edges += 1,
            2 if forward != 1 => t.misoriented_edges += 1,
            2 => {}
            _ => t.non_manifold_edges += 1,
        }
    }
    // A manifold vertex's (v, w) links chain into a single cycle.
    for fan in fans.iter().filter(|f| !f.is_empty()) {
        let next: HashMap<u32, u32> = fan.iter().copied().collect();
        let start = fan[0].0;
        let (mut v, mut steps) = (start, 0);
        while let Some(&w) = next.get(&v) {
            v = w;
            steps += 1;
            if v == start || steps > fan.len() {
                break;
            }
        }
        if v != start || steps != fan.len() || next.len() != fan.len() {
            t.non_manifold_vertices += 1;
        }
    }
    // Components by union-find over triangle edges.
    let mut parent: Vec<u32> = (0..vertex_count as u32).collect();
    fn find(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            parent[x as usize] = parent[parent[x as usize] as usize];
            x = parent[x as usize];
        }
        x
    }
    for &(a, b) in directed.keys() {
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        if ra != rb {
            parent[ra as usize] = rb;
        }
    }
    t.components = (0..vertex_count as u32)
        .filter(|&v| used[v as usize] && find(&mut parent, v) == v)
        .count();
    t
}
