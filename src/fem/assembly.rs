//! Global assembly of the membrane: the element table (one per triangle slot), the lumped
//! mass and the stiffness blocks in a fixed pattern, refreshed every step (co-rotation
//! changes values, not the pattern) and updated incrementally by a cut's
//! [`crate::MeshDelta`] (thesis 3.20: `K' = K0 - Σ old + Σ G_i K_i G_iᵀ`).

use std::collections::BTreeMap;

use nalgebra::{Matrix3, Matrix3x2, Point3, Vector3};

use super::Material;
use super::bending::{STENCIL_PAIRS, Stencil, stencil};
use super::blocks::SymmetricBlocks;
use super::element::{CORNER_PAIRS as PAIRS, RestElement};
use crate::mesh::MeshDelta;
use crate::mesh::{Mesh, TriangleId, VertexId};
use crate::reuse::Marks;
use crate::solve::SymmetricCsc;
use crate::{Error, Result};

fn check_positions(mesh: &Mesh, x: &[Point3<f64>]) -> Result<()> {
    check_positions_of(mesh, x, 0..x.len())
}

/// [`check_positions`] with the finiteness of `vertices` only (the length in full): a cut
/// reads the positions of the vertices it changed, and no other.
fn check_positions_of(
    mesh: &Mesh,
    x: &[Point3<f64>],
    vertices: impl IntoIterator<Item = usize>,
) -> Result<()> {
    if x.len() != mesh.vertex_count() {
        return Err(Error::field(
            "positions",
            format!(
                "{} given for a mesh of {} vertices",
                x.len(),
                mesh.vertex_count()
            ),
        ));
    }
    if let Some((v, axis, value)) = vertices.into_iter().find_map(|v| {
        ["x", "y", "z"]
            .into_iter()
            .zip(x[v].iter())
            .find(|(_, c)| !c.is_finite())
            .map(|(a, c)| (v, a, *c))
    }) {
        return Err(Error::NonFiniteCoordinate {
            vertex: v,
            axis,
            value,
        });
    }
    Ok(())
}

#[derive(Clone, Debug)]
struct ElementSlot {
    vertices: [u32; 3],
    rest: RestElement,
    slots: [u32; 6],
    /// The committed rotation and the one a trial refresh computed from it, in the slots
    /// [`Assembly::committed`] names (see [`Assembly::refresh_trial`]).
    rotations: [Matrix3x2<f64>; 2],
    /// The six blocks last added to the global matrix, to take them out again.
    added: [Matrix3<f64>; 6],
    mass: f64,
}

/// The assembled membrane: element table, lumped mass, stiffness blocks, elastic forces.
#[derive(Clone, Debug)]
pub struct Assembly {
    material: Material,
    elements: Vec<ElementSlot>,
    stiffness: SymmetricBlocks,
    mass: Vec<f64>,
    forces: Vec<Vector3<f64>>,
    energy: f64,
    pattern_version: u64,
    /// Bending stencils keyed by their triangle pair (sorted), with their block slots;
    /// empty unless the material bends. A B-tree so that summation order is the same
    /// however the map was built (snapshots step bit for bit).
    bending: BTreeMap<(u32, u32), (Stencil, [u32; 10])>,
    /// Which of each element's two rotation slots holds the committed rotation: a trial
    /// refresh writes the other, and committing it flips this index, so a step that
    /// fails after its refresh leaves the rotations (part of the state: the fallback of
    /// collapsed elements) as they were, at no copying cost.
    committed: usize,
    /// The re-summing's sets of touched vertices, re-summed block slots and user
    /// elements, kept between cuts (their clearing costs what the cut touched).
    scratch: ResumScratch,
    /// Each element's forces and energy, when its work is shared among threads
    /// ([`Assembly::refresh_trial_on`]); kept between steps.
    element_forces: Vec<([Vector3<f64>; 3], f64)>,
}

/// See [`Assembly::resum_blocks_around`].
#[derive(Clone, Debug, Default)]
struct ResumScratch {
    touched: Marks,
    resummed: Marks,
    users: Marks,
}

/// Add element `e`'s forces, energy and stiffness blocks (its `added`) into the sums.
fn sum_element(
    (forces, stiffness, total): (&mut [Vector3<f64>], &mut SymmetricBlocks, &mut f64),
    e: &ElementSlot,
    element_forces: &[Vector3<f64>; 3],
    energy: f64,
) {
    *total += energy;
    for (i, f) in element_forces.iter().enumerate() {
        forces[e.vertices[i] as usize] += f;
    }
    for (k, &(i, j)) in PAIRS.iter().enumerate() {
        stiffness.add(e.slots[k], e.vertices[i], e.vertices[j], &e.added[k]);
    }
}

/// The most threads an element pass is shared among.
pub const MAX_ELEMENT_THREADS: usize = 64;

/// Fewer elements a thread than this, and the pass stays on one: starting and joining a
/// thread costs about what a few hundred elements' work does.
const MIN_ELEMENTS_PER_THREAD: usize = 512;

impl Assembly {
    /// Assemble `mesh` (rest state from its positions) at current positions `x`, one per
    /// vertex.
    pub fn new(mesh: &Mesh, material: &Material, x: &[Point3<f64>]) -> Result<Assembly> {
        material.validate().map_err(|e| e.within("material"))?;
        check_positions(mesh, x)?;
        let mut a = Assembly {
            material: *material,
            elements: Vec::with_capacity(mesh.triangle_count()),
            stiffness: SymmetricBlocks::default(),
            mass: vec![0.0; mesh.vertex_count()],
            forces: vec![Vector3::zeros(); mesh.vertex_count()],
            energy: 0.0,
            pattern_version: 0,
            bending: BTreeMap::new(),
            committed: 0,
            scratch: ResumScratch::default(),
            element_forces: Vec::new(),
        };
        for t in 0..mesh.triangle_count() {
            let slot = a.make_element(mesh, TriangleId(t as u32), x);
            a.elements.push(slot);
        }
        let all: Vec<TriangleId> = (0..mesh.triangle_count())
            .map(TriangleId::from_index)
            .collect();
        a.add_stencils_around(mesh, &all);
        a.refresh(x)?;
        Ok(a)
    }

    fn make_element(&mut self, mesh: &Mesh, t: TriangleId, x: &[Point3<f64>]) -> ElementSlot {
        let tri = mesh.triangle(t).expect("triangle ids come from the mesh");
        let vertices = tri.vertices.map(|v| v.0);
        let rest_corners = mesh.corners(t).expect("triangle ids come from the mesh");
        let rest = RestElement::new(&rest_corners, &self.material);
        let previous = RestElement::rest_rotation(&rest_corners);
        let current = vertices.map(|v| x[v as usize]);
        let rotation = rest.rotation(&current, &previous);
        let slots = PAIRS.map(|(i, j)| self.stiffness.acquire(vertices[i], vertices[j]));
        let mass = self.material.density * self.material.thickness * rest.area / 3.0;
        for v in vertices {
            self.mass[v as usize] += mass;
        }
        let mut e = ElementSlot {
            vertices,
            rest,
            slots,
            rotations: [rotation; 2],
            added: [Matrix3::zeros(); 6],
            mass,
        };
        // Its blocks are summed into the matrix by whoever made it: a refresh (a fresh
        // assembly) or the re-sum of the touched blocks (a cut's update).
        e.rest.evaluate_into(&current, rotation, &mut e.added);
        e
    }

    /// Bending stencils for the interior edges of `triangles` not yet present.
    fn add_stencils_around(&mut self, mesh: &Mesh, triangles: &[TriangleId]) {
        let k = self.material.bending;
        if k <= 0.0 {
            return;
        }
        for &t in triangles {
            for n in (0..3).filter_map(|i| mesh.neighbour(t, i)) {
                let key = (t.0.min(n.0), t.0.max(n.0));
                if self.bending.contains_key(&key) {
                    continue;
                }
                if let Some(st) = stencil(mesh, TriangleId(key.0), TriangleId(key.1), k) {
                    let v = st.vertices;
                    let slots = STENCIL_PAIRS.map(|(i, j)| self.stiffness.acquire(v[i], v[j]));
                    for (m, &(i, j)) in STENCIL_PAIRS.iter().enumerate() {
                        self.stiffness.add(
                            slots[m],
                            v[i],
                            v[j],
                            &(Matrix3::identity() * st.hessian[m]),
                        );
                    }
                    self.bending.insert(key, (st, slots));
                }
            }
        }
    }

    /// Take out the stencils that use any of `triangles` (as they were).
    fn remove_stencils_of(&mut self, triangles: &[TriangleId]) {
        if self.bending.is_empty() {
            return;
        }
        let gone: Vec<(u32, u32)> = self
            .bending
            .keys()
            .copied()
            .filter(|(a, b)| {
                triangles.binary_search(&TriangleId(*a)).is_ok()
                    || triangles.binary_search(&TriangleId(*b)).is_ok()
            })
            .collect();
        for key in gone {
            if let Some((st, slots)) = self.bending.remove(&key) {
                let v = st.vertices;
                for (m, &(i, j)) in STENCIL_PAIRS.iter().enumerate() {
                    self.stiffness.subtract(
                        slots[m],
                        v[i],
                        v[j],
                        &(Matrix3::identity() * st.hessian[m]),
                    );
                    self.stiffness.release(slots[m]);
                }
            }
        }
    }

    /// Give up an element's blocks. Its contributions are not subtracted: every block of
    /// it lies at vertices the update touches, which are summed afresh afterwards
    /// (`resum_blocks_around`), as are their masses (`recount_mass`).
    fn remove_element(&mut self, e: &ElementSlot) {
        for &slot in &e.slots {
            self.stiffness.release(slot);
        }
    }

    /// Recompute every element's rotation, forces and stiffness at positions `x` (one per
    /// vertex, finite), in the fixed pattern, and keep the new rotations. An `Err` naming
    /// the count or the vertex otherwise, the assembly unchanged.
    pub fn refresh(&mut self, x: &[Point3<f64>]) -> Result<()> {
        self.refresh_trial(x)?;
        self.commit_rotations();
        Ok(())
    }

    /// As [`Assembly::refresh`], but the new rotations are a trial: [`Assembly::rotations`]
    /// still gives the committed ones (from which the trial ones were computed) until
    /// [`Assembly::commit_rotations`]. Forces, stiffness and energy are those at `x`
    /// either way. A step refreshes this way and commits only once it has succeeded, so
    /// a failed step leaves the state as it was; refreshing again at the same positions
    /// gives the same trial, so the next step is the same as if the failed one had not
    /// been tried. Refused like [`Assembly::refresh`].
    pub fn refresh_trial(&mut self, x: &[Point3<f64>]) -> Result<()> {
        self.refresh_trial_on(x, 1)
    }

    /// [`Assembly::refresh_trial`] with the elements' own work (each one's rotation,
    /// forces and stiffness blocks, independent of the others) shared among `threads`
    /// threads, this one among them; the sums into the global forces and matrix stay on
    /// this thread in element order, so the result is the same to the bit for any count.
    /// One thread (or 0) is `refresh_trial` itself, with no thread started.
    pub fn refresh_trial_on(&mut self, x: &[Point3<f64>], threads: usize) -> Result<()> {
        self.check_current(x)?;
        self.stiffness.zero_values();
        self.forces.fill(Vector3::zeros());
        self.energy = 0.0;
        let (old, new) = (self.committed, 1 - self.committed);
        let threads = threads.clamp(1, MAX_ELEMENT_THREADS);
        if threads > 1 && self.elements.len() >= MIN_ELEMENTS_PER_THREAD * threads {
            self.evaluate_shared(x, old, new, threads);
        } else {
            for e in &mut self.elements {
                let current = e.vertices.map(|v| x[v as usize]);
                e.rotations[new] = e.rest.rotation(&current, &e.rotations[old]);
                let (forces, energy) =
                    e.rest
                        .evaluate_into(&current, e.rotations[new], &mut e.added);
                let sums = (&mut self.forces[..], &mut self.stiffness, &mut self.energy);
                sum_element(sums, e, &forces, energy);
            }
        }
        for (&(first, _), (st, slots)) in &self.bending {
            let v = st.vertices;
            if let Some(rest) = &st.rest_bend {
                // The rest curvature, carried by the first triangle's rotation.
                let q = self.elements[first as usize].rotations[new];
                let bend = rest_bend_now(&q, rest);
                let mut now = Vector3::zeros();
                for (i, &w) in st.weights.iter().enumerate() {
                    self.forces[v[i] as usize] += bend * w;
                    now += x[v[i] as usize].coords * w;
                }
                self.energy += 0.5 * rest.dot(rest) * st.scale - bend.dot(&now);
            }
            for (m, &(i, j)) in STENCIL_PAIRS.iter().enumerate() {
                let q = st.hessian[m];
                self.stiffness
                    .add(slots[m], v[i], v[j], &(Matrix3::identity() * q));
                let (xi, xj) = (x[v[i] as usize].coords, x[v[j] as usize].coords);
                // f = -Q x; each off-diagonal entry stands for (i, j) and (j, i).
                self.forces[v[i] as usize] -= xj * q;
                if i != j {
                    self.forces[v[j] as usize] -= xi * q;
                    self.energy += q * xi.dot(&xj);
                } else {
                    self.energy += 0.5 * q * xi.dot(&xi);
                }
            }
        }
        Ok(())
    }

    /// The elements' work of [`Assembly::refresh_trial_on`] on `threads` threads, then
    /// the sums on this one, in element order.
    fn evaluate_shared(&mut self, x: &[Point3<f64>], old: usize, new: usize, threads: usize) {
        let mut own = std::mem::take(&mut self.element_forces);
        own.clear();
        own.resize(self.elements.len(), ([Vector3::zeros(); 3], 0.0));
        let chunk = self.elements.len().div_ceil(threads);
        let work = |elements: &mut [ElementSlot], out: &mut [([Vector3<f64>; 3], f64)]| {
            for (e, out) in elements.iter_mut().zip(out) {
                let current = e.vertices.map(|v| x[v as usize]);
                e.rotations[new] = e.rest.rotation(&current, &e.rotations[old]);
                *out = e
                    .rest
                    .evaluate_into(&current, e.rotations[new], &mut e.added);
            }
        };
        std::thread::scope(|scope| {
            let mut parts = self.elements.chunks_mut(chunk).zip(own.chunks_mut(chunk));
            let mine = parts.next();
            for (elements, out) in parts {
                scope.spawn(move || work(elements, out));
            }
            if let Some((elements, out)) = mine {
                work(elements, out);
            }
        });
        for (e, (forces, energy)) in self.elements.iter().zip(&own) {
            let sums = (&mut self.forces[..], &mut self.stiffness, &mut self.energy);
            sum_element(sums, e, forces, *energy);
        }
        self.element_forces = own;
    }

    /// The check [`Assembly::refresh_trial`] makes of the positions before it writes
    /// anything (their count and that each is finite): the only way it fails.
    pub fn check_positions(&self, x: &[Point3<f64>]) -> Result<()> {
        self.check_current(x)
    }

    /// Current positions as a refresh needs them: one per vertex, every coordinate finite.
    fn check_current(&self, x: &[Point3<f64>]) -> Result<()> {
        if x.len() != self.mass.len() {
            return Err(Error::field(
                "positions",
                format!("{} given for {} vertices", x.len(), self.mass.len()),
            ));
        }
        if let Some((v, axis)) = x
            .iter()
            .enumerate()
            .find_map(|(v, p)| p.iter().position(|c| !c.is_finite()).map(|a| (v, a)))
        {
            return Err(Error::NonFiniteCoordinate {
                vertex: v,
                axis: ["x", "y", "z"][axis],
                value: x[v][axis],
            });
        }
        Ok(())
    }

    /// Keep the rotations of the last [`Assembly::refresh_trial`].
    pub fn commit_rotations(&mut self) {
        self.committed = 1 - self.committed;
    }

    /// Reserve room for this many more vertices and triangles (the mesh's
    /// [`Mesh::reserve`] for the matrices), so taking a cut in does not reallocate the
    /// element table or rehash the block index inside a frame. An `Err` naming the count
    /// when the room cannot be had; the assembly is unchanged either way.
    pub fn reserve(&mut self, vertices: usize, triangles: usize) -> Result<()> {
        self.elements
            .try_reserve(triangles)
            .map_err(|_| Error::cannot_reserve("triangles", triangles))?;
        self.mass
            .try_reserve(vertices)
            .map_err(|_| Error::cannot_reserve("vertices", vertices))?;
        self.forces
            .try_reserve(vertices)
            .map_err(|_| Error::cannot_reserve("vertices", vertices))?;
        // About three new vertex pairs per new triangle (its edges, shared by two, and its
        // corners' own blocks).
        self.stiffness
            .reserve(triangles.saturating_mul(3))
            .map_err(|_| Error::cannot_reserve("triangles", triangles))?;
        // The re-summing's sets sized now, not by the first cut.
        let vertex_bound = self.mass.len().saturating_add(vertices);
        let slot_bound = self
            .stiffness
            .slot_count()
            .saturating_add(triangles.saturating_mul(3));
        let element_bound = self.elements.len().saturating_add(triangles);
        self.scratch
            .touched
            .try_reserve(vertex_bound)
            .and_then(|_| self.scratch.resummed.try_reserve(slot_bound))
            .and_then(|_| self.scratch.users.try_reserve(element_bound))
            .map_err(|_| Error::cannot_reserve("triangles", triangles))
    }

    /// Take a cut's changes in: remove the contributions of rewritten triangle slots, add
    /// those of the slots' new triangles and of appended ones, extend the mass for new
    /// vertices. `x` holds current positions for every vertex of the new mesh (finite where a
    /// changed triangle reads them). Elastic
    /// forces are not recomputed (the next [`Assembly::refresh`] does it).
    pub fn apply_delta(&mut self, mesh: &Mesh, delta: &MeshDelta, x: &[Point3<f64>]) -> Result<()> {
        // The changed triangles' corners are the positions this reads.
        let read = delta.changed_triangles.iter().flat_map(|t| {
            mesh.triangle(*t)
                .map_or([usize::MAX; 3], |tri| tri.vertices.map(|v| v.index()))
        });
        check_positions_of(mesh, x, read.filter(|&v| v < x.len()))?;
        if mesh.triangle_count() < self.elements.len() {
            return Err(Error::field(
                "delta",
                "the mesh has fewer triangles than the assembly: not this mesh's delta",
            ));
        }
        // A cut only adds vertices: a mesh with fewer is another mesh, whose vertex ids
        // the old elements would index past.
        if mesh.vertex_count() < self.mass.len() {
            return Err(Error::field(
                "delta",
                "the mesh has fewer vertices than the assembly: not this mesh's delta",
            ));
        }
        let appended = self.elements.len()..mesh.triangle_count();
        let listed = delta
            .changed_triangles
            .iter()
            .filter(|t| t.index() >= self.elements.len())
            .count();
        if listed != appended.len()
            || delta
                .changed_triangles
                .iter()
                .any(|t| t.index() >= mesh.triangle_count())
        {
            return Err(Error::field(
                "delta.changed_triangles",
                "must list every appended triangle and none beyond the mesh",
            ));
        }
        let mut changed = delta.changed_triangles.clone();
        changed.sort_unstable();
        changed.dedup();
        self.mass.resize(mesh.vertex_count(), 0.0);
        self.forces.resize(mesh.vertex_count(), Vector3::zeros());
        self.remove_stencils_of(&changed);
        // The vertices whose lumped mass the cut changes: those of the old elements and of
        // the new ones.
        let mut touched: Vec<u32> = Vec::new();
        for &t in &changed {
            if t.index() < self.elements.len() {
                let old = self.elements[t.index()].clone();
                touched.extend(old.vertices);
                self.remove_element(&old);
            }
        }
        // Moved vertices (node snapping) change the rest shape of every element around
        // them: those are in `changed_triangles` too.
        for &t in &changed {
            let fresh = self.make_element(mesh, t, x);
            if t.index() < self.elements.len() {
                self.elements[t.index()] = fresh;
            } else {
                debug_assert_eq!(t.index(), self.elements.len(), "appended in id order");
                self.elements.push(fresh);
            }
        }
        for &t in &changed {
            touched.extend(self.elements[t.index()].vertices);
        }
        touched.sort_unstable();
        touched.dedup();
        self.add_stencils_around(mesh, &changed);
        self.resum_blocks_around(mesh, &touched);
        self.recount_mass(mesh, touched);
        self.pattern_version += 1;
        Ok(())
    }

    /// Sum every stiffness block at a touched vertex (sorted) afresh from its users, in
    /// the order a fresh assembly adds them: elements by triangle id, then bending
    /// stencils by key. Subtracting old contributions and adding new ones left rounding
    /// behind, which grew with the number of cuts over a block (1.1e-12 of the largest
    /// entry after three cuts with smoothing, past the 1e-12 the incremental assembly
    /// promises); now the touched blocks equal a fresh assembly's to the bit. Every user
    /// of a block at vertex `a` holds `a`, so it lies in `a`'s star: the stars of the
    /// touched vertices hold every user of every block re-summed.
    fn resum_blocks_around(&mut self, mesh: &Mesh, touched: &[u32]) {
        // Sets kept between cuts, not fresh flags: a cut touches a few hundred vertices,
        // whose stars hold about a thousand elements and several thousand blocks, of a
        // model that may have millions.
        let Assembly {
            elements,
            stiffness,
            bending,
            scratch,
            mass,
            ..
        } = self;
        let ResumScratch {
            touched: is_touched,
            resummed,
            users: is_user,
        } = scratch;
        is_touched.reset(mass.len());
        for &v in touched {
            is_touched.insert(v as usize);
        }
        let mut users: Vec<TriangleId> = touched
            .iter()
            .flat_map(|&v| mesh.triangles_around(VertexId(v)).iter().copied())
            .collect();
        users.sort_unstable();
        users.dedup();
        resummed.reset(stiffness.slot_count());
        for &t in &users {
            let e = &elements[t.index()];
            for (k, &(i, j)) in PAIRS.iter().enumerate() {
                let slot = e.slots[k] as usize;
                if (is_touched.contains(e.vertices[i] as usize)
                    || is_touched.contains(e.vertices[j] as usize))
                    && resummed.insert(slot)
                {
                    stiffness.set(e.slots[k], &Matrix3::zeros());
                }
            }
        }
        for &t in &users {
            let e = &elements[t.index()];
            for (k, &(i, j)) in PAIRS.iter().enumerate() {
                if resummed.contains(e.slots[k] as usize) {
                    stiffness.add(e.slots[k], e.vertices[i], e.vertices[j], &e.added[k]);
                }
            }
        }
        if bending.is_empty() {
            return;
        }
        is_user.reset(elements.len());
        for &t in &users {
            is_user.insert(t.index());
        }
        // A block at a touched vertex that only stencils use now (two opposite vertices
        // of a stencil, whose shared element the cut replaced) kept that element's part:
        // it is summed afresh too (a hunt of tests/incremental_assembly.rs, seed 32, found
        // one 40.5 off in 4,773). Every stencil using a block at a touched vertex has a
        // user triangle, the one holding that vertex.
        for (&(a, b), (st, stencil_slots)) in bending.iter() {
            if !is_user.contains(a as usize) && !is_user.contains(b as usize) {
                continue;
            }
            let v = st.vertices;
            for (m, &(i, j)) in STENCIL_PAIRS.iter().enumerate() {
                let slot = stencil_slots[m] as usize;
                if (is_touched.contains(v[i] as usize) || is_touched.contains(v[j] as usize))
                    && resummed.insert(slot)
                {
                    stiffness.set(stencil_slots[m], &Matrix3::zeros());
                }
            }
        }
        for (&(a, b), (st, stencil_slots)) in bending.iter() {
            if !is_user.contains(a as usize) && !is_user.contains(b as usize) {
                continue;
            }
            let v = st.vertices;
            for (m, &(i, j)) in STENCIL_PAIRS.iter().enumerate() {
                if resummed.contains(stencil_slots[m] as usize) {
                    stiffness.add(
                        stencil_slots[m],
                        v[i],
                        v[j],
                        &(Matrix3::identity() * st.hessian[m]),
                    );
                }
            }
        }
    }

    /// Sum the lumped mass of each listed vertex afresh over its star, in triangle id
    /// order — the order [`Assembly::new`] adds them in, so the result is the fresh
    /// assembly's to the bit. Subtracting old elements' shares and adding new ones left
    /// rounding behind instead: a vertex whose star had shrunk to one sliver kept
    /// -5e-20 kg (fuzz), a negative mass its own snapshot refused to load.
    fn recount_mass(&mut self, mesh: &Mesh, mut vertices: Vec<u32>) {
        vertices.sort_unstable();
        vertices.dedup();
        let mut star: Vec<TriangleId> = Vec::new();
        for v in vertices {
            star.clear();
            star.extend_from_slice(mesh.triangles_around(VertexId(v)));
            star.sort_unstable();
            self.mass[v as usize] = star
                .iter()
                .fold(0.0, |sum, t| sum + self.elements[t.index()].mass);
        }
    }

    /// Elastic energy at positions `x` (one per vertex), without touching the assembly.
    pub fn elastic_energy_at(&self, x: &[Point3<f64>]) -> f64 {
        self.elements
            .iter()
            .map(|e| {
                let current = e
                    .vertices
                    .map(|v| x.get(v as usize).copied().unwrap_or(Point3::origin()));
                let q = e.rest.rotation(&current, &e.rotations[self.committed]);
                let mut blocks = [Matrix3::zeros(); 6];
                e.rest.evaluate_into(&current, q, &mut blocks).1
            })
            .sum::<f64>()
            + self.bending_energy_at(x)
    }

    fn bending_energy_at(&self, x: &[Point3<f64>]) -> f64 {
        let at = |v: u32| {
            x.get(v as usize)
                .copied()
                .unwrap_or(Point3::origin())
                .coords
        };
        self.bending
            .iter()
            .map(|(&(first, _), (st, _))| {
                let rest_term = st.rest_bend.as_ref().map_or(0.0, |rest| {
                    let e = &self.elements[first as usize];
                    let current = e.vertices.map(|v| Point3::from(at(v)));
                    let q = e.rest.rotation(&current, &e.rotations[self.committed]);
                    let bend = rest_bend_now(&q, rest);
                    let now = (0..4).fold(Vector3::zeros(), |s, i| {
                        s + at(st.vertices[i]) * st.weights[i]
                    });
                    0.5 * rest.dot(rest) * st.scale - bend.dot(&now)
                });
                rest_term
                    + STENCIL_PAIRS
                        .iter()
                        .zip(&st.hessian)
                        .map(|(&(i, j), &q)| {
                            let d = q * at(st.vertices[i]).dot(&at(st.vertices[j]));
                            if i == j { 0.5 * d } else { d }
                        })
                        .sum::<f64>()
            })
            .sum()
    }

    /// Bending stencils in the assembly (0 unless the material bends).
    pub fn bending_stencils(&self) -> usize {
        self.bending.len()
    }

    /// The whole stiffness matrix over every DOF, vertex-major (x, y, z of vertex 0, ...).
    pub fn stiffness_matrix(&self) -> SymmetricCsc {
        let mut entries = Vec::with_capacity(18 * self.stiffness.len());
        for ((i, j), b, _) in self.stiffness.iter() {
            let (i, j) = (3 * i as usize, 3 * j as usize);
            for r in 0..3 {
                for c in 0..3 {
                    entries.push((i + r, j + c, b[(r, c)]));
                    if i != j {
                        entries.push((j + c, i + r, b[(r, c)]));
                    }
                }
            }
        }
        SymmetricCsc::from_triplets_in_range(vec![0; 3 * self.mass.len() + 1], &entries)
    }

    /// The lumped mass matrix over every DOF, vertex-major.
    pub fn mass_matrix(&self) -> SymmetricCsc {
        let entries: Vec<(usize, usize, f64)> = self
            .mass
            .iter()
            .enumerate()
            .flat_map(|(v, &m)| (0..3).map(move |k| (3 * v + k, 3 * v + k, m)))
            .collect();
        SymmetricCsc::from_triplets_in_range(vec![0; 3 * self.mass.len() + 1], &entries)
    }

    /// The material.
    pub fn material(&self) -> &Material {
        &self.material
    }

    /// The stiffness blocks.
    pub(crate) fn stiffness(&self) -> &SymmetricBlocks {
        &self.stiffness
    }

    /// Lumped mass per vertex, kg.
    pub fn mass(&self) -> &[f64] {
        &self.mass
    }

    /// Elastic forces per vertex at the last refresh.
    pub fn forces(&self) -> &[Vector3<f64>] {
        &self.forces
    }

    /// Elastic energy at the last refresh, J.
    pub fn energy(&self) -> f64 {
        self.energy
    }

    /// Changes whenever the pattern may have changed (after a cut).
    pub(crate) fn pattern_version(&self) -> u64 {
        self.pattern_version
    }

    /// Put back the parts of the state a snapshot stores: the lumped masses and the
    /// element rotations (the fallback of collapsed elements: history a fresh assembly
    /// cannot recompute). The masses now equal a fresh assembly's to the bit (every
    /// vertex a cut touches is summed afresh); they stay in the snapshot so that one
    /// written by a version that kept them by subtraction loads to the state it saved.
    pub fn restore(&mut self, mass: Vec<f64>, rotations: Vec<Matrix3x2<f64>>) -> Result<()> {
        if mass.len() != self.mass.len() {
            return Err(Error::field(
                "mass",
                format!("{} given for {} vertices", mass.len(), self.mass.len()),
            ));
        }
        if let Some(v) = mass.iter().position(|m| !(m.is_finite() && *m >= 0.0)) {
            return Err(Error::field(
                format!("mass[{v}]"),
                "must be finite and non-negative",
            ));
        }
        if rotations.len() != self.elements.len() {
            return Err(Error::field(
                "rotations",
                format!(
                    "{} given for {} elements",
                    rotations.len(),
                    self.elements.len()
                ),
            ));
        }
        if let Some(t) = rotations
            .iter()
            .position(|r| r.iter().any(|c| !c.is_finite()))
        {
            return Err(Error::field(format!("rotations[{t}]"), "must be finite"));
        }
        self.mass = mass;
        for (e, r) in self.elements.iter_mut().zip(rotations) {
            e.rotations = [r; 2];
        }
        Ok(())
    }

    /// The largest principal stress of element `t` at positions `x` (one per vertex)
    /// with the committed rotation, Pa (the membrane's force per length over the
    /// thickness), and that stress's direction in the element's rest plane as a unit
    /// vector of the rest space; `None` for a slot or positions out of range.
    pub fn principal_stress(
        &self,
        mesh: &Mesh,
        t: TriangleId,
        x: &[Point3<f64>],
    ) -> Option<(f64, Vector3<f64>)> {
        let e = self.elements.get(t.index())?;
        let current = [0, 1, 2].map(|k| x.get(e.vertices[k] as usize).copied());
        let current = [current[0]?, current[1]?, current[2]?];
        let (stress, direction) = e
            .rest
            .principal_stress(&current, &e.rotations[self.committed]);
        // The rest plane's frame, as the element's rest corners were laid out in it.
        let frame = RestElement::rest_rotation(&mesh.corners(t)?);
        Some((stress / self.material.thickness, frame * direction))
    }

    /// The most stressed element at positions `x`, with its [`Assembly::principal_stress`];
    /// `None` for an empty assembly or positions of the wrong count. Ties go to the
    /// lower slot.
    pub fn most_stressed(
        &self,
        mesh: &Mesh,
        x: &[Point3<f64>],
    ) -> Option<(TriangleId, f64, Vector3<f64>)> {
        if x.len() != self.mass.len() {
            return None;
        }
        let mut best: Option<(usize, f64)> = None;
        for (t, e) in self.elements.iter().enumerate() {
            let current = e.vertices.map(|v| x[v as usize]);
            let (stress, _) = e
                .rest
                .principal_stress(&current, &e.rotations[self.committed]);
            if stress.is_finite() && best.is_none_or(|(_, s)| stress > s) {
                best = Some((t, stress));
            }
        }
        let t = TriangleId::from_index(best?.0);
        let (stress, direction) = self.principal_stress(mesh, t, x)?;
        Some((t, stress, direction))
    }

    /// The element rotations, per triangle slot (for tests and diagnostics).
    pub fn rotations(&self) -> impl Iterator<Item = &Matrix3x2<f64>> {
        self.elements.iter().map(|e| &e.rotations[self.committed])
    }
}

/// A stencil's rest curvature vector now: its rest-frame coordinates on the first
/// triangle's current frame (the element's two in-plane axes and their normal).
fn rest_bend_now(q: &Matrix3x2<f64>, rest: &Vector3<f64>) -> Vector3<f64> {
    let (a, b) = (q.column(0).into_owned(), q.column(1).into_owned());
    a * rest.x + b * rest.y + a.cross(&b) * rest.z
}
