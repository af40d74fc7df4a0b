//! All soft tissue of one hand, and one simulation step of it: follow, collision,
//! deformation, incompressibility (paper §3.2–3.4).

use glam::{DQuat, DVec3};

use crate::anatomy::{Digit, HandModel, Side};
use crate::collision::CollisionLayer;
use crate::skeleton::{BoneId, BonePose};

use super::integrate::{Integrator, IntegratorWorkspace, substep};
use super::mesh::{EllipsoidSpec, TissueMaterial, TissueMesh};
use super::springs::{spring_forces, stiffest_mode};
use super::volume::{VolumeWorkspace, restore_volume_and_velocity};

/// Which parts of the hand carry tissue and how finely it is resolved.
#[derive(Clone, Debug, PartialEq, bevy_reflect::Reflect)]
pub struct TissueConfig {
    /// Resolution level: 1 is the paper's (40 nodes per phalanx, about 700 in all); level n
    /// has about n² times as many nodes.
    pub resolution: usize,
    /// Tissue on the phalanxes of each digit, indexed by [`Digit::index`].
    pub digits: [bool; Digit::COUNT],
    /// Tissue on the palm.
    pub palm: bool,
    /// The material.
    pub material: TissueMaterial,
}

impl Default for TissueConfig {
    fn default() -> Self {
        Self {
            resolution: 1,
            digits: [true; Digit::COUNT],
            palm: true,
            material: TissueMaterial::default(),
        }
    }
}

/// How each step is integrated.
#[derive(Clone, Copy, Debug, PartialEq, bevy_reflect::Reflect)]
pub struct TissueStepOptions {
    /// The integrator.
    pub integrator: Integrator,
    /// Fixed number of integration substeps per collision substep, or 0 to choose it from the
    /// stiffest-mode estimate so the integrator is stable.
    pub substeps: u32,
    /// Relative volume tolerance of the incompressibility projection.
    pub volume_tolerance: f64,
    /// Most volume projection passes.
    pub volume_passes: u32,
    /// Most detect-and-project passes per collision substep. Passes stop as soon as nothing
    /// penetrates; 16 (was 8) resolves the dents of held contacts in the 10⁴ steps of fist and
    /// extension of `tests/stability.rs` (with 8 it prints up to 0.06 mm after resolution).
    pub collision_passes: u32,
    /// A mesh sleeps when no node moves faster than this relative to its bone (m/s).
    pub sleep_speed: f64,
}

impl Default for TissueStepOptions {
    fn default() -> Self {
        Self {
            integrator: Integrator::default(),
            substeps: 0,
            volume_tolerance: 1e-4,
            volume_passes: 3,
            collision_passes: 16,
            sleep_speed: 1e-4,
        }
    }
}

/// What one tissue step did.
#[derive(Clone, Copy, Debug, Default, PartialEq, bevy_reflect::Reflect)]
pub struct TissueStepStats {
    /// Node updates integrated, summed over meshes and substeps divided by substeps: the nodes
    /// of awake meshes.
    pub nodes_integrated: usize,
    /// Mesh pairs whose boxes overlapped and were tested node by node.
    pub pairs_tested: usize,
    /// Nodes found inside another mesh.
    pub contacts: usize,
    /// Deepest penetration before resolution (m).
    pub max_penetration_before: f64,
    /// Deepest penetration after the whole step (m).
    pub max_penetration_after: f64,
    /// Largest |V − V₀|/V₀ over meshes after the step.
    pub max_volume_error: f64,
    /// Collision substeps (so that no node moves more than the layer thickness in one).
    pub collision_substeps: u32,
    /// Integration substeps per collision substep (the largest over meshes).
    pub integration_substeps: u32,
    /// Microseconds in collision.
    pub collision_us: f64,
    /// Microseconds in deformation and volume restoration.
    pub deformation_us: f64,
}

/// One mesh and the bone it rides on.
pub struct TissuePart {
    /// The bone it is attached to, or `None` for the palm (the hand frame itself).
    pub bone: Option<usize>,
    /// Which bone, for display.
    pub id: Option<BoneId>,
    /// The mesh, in the bone frame.
    pub mesh: TissueMesh,
    /// Its collision layer.
    pub layer: CollisionLayer,
    /// Skips integration while nothing touches it and it is at rest.
    pub sleeping: bool,
    /// Nodes held this step: attached, or on a contact plane.
    pub pinned: Vec<bool>,
    /// Per surface node, the part it rests against (a contact that persists from step to
    /// step while the node touches and is pressed into it), or [`NO_CONTACT`].
    contact_with: Vec<u32>,
    /// Per surface node in contact, the contact plane in the other part's bone frame: the
    /// point the node was projected to (m) and the other part's outward unit normal.
    contact_plane: Vec<(DVec3, DVec3)>,
    normals: Vec<DVec3>,
    /// Positions at the start of the step, for the displacement bound (m).
    start: Vec<DVec3>,
    /// Largest node displacement in the bone frame over the last step (m).
    pub last_displacement: f64,
    world: Vec<DVec3>,
    world_normals: Vec<DVec3>,
    movable: Vec<bool>,
    /// Surface positions (bone frame, m) the normals and the layer were last computed from.
    layer_positions: Vec<DVec3>,
}

/// Every soft-tissue mesh of a hand.
pub struct TissueSystem {
    /// The meshes.
    pub parts: Vec<TissuePart>,
    integrator_ws: IntegratorWorkspace,
    volume_ws: VolumeWorkspace,
    mode_scratch: Vec<(f64, f64)>,
    contacts: Vec<Contact>,
    /// Bone poses of the current collision substep, reused.
    interpolated: Vec<BonePose>,
    /// Spring forces of one part, for the contact release test (N).
    forces: Vec<DVec3>,
}

/// Marks a surface node with no persistent contact.
const NO_CONTACT: u32 = u32::MAX;

/// A node that rested on another mesh stays in contact while it lies within this distance
/// (m) of its contact plane, on either side, and its springs press it towards that mesh.
/// Without the memory a node left exactly on the surface by the projection is free at the
/// next step, its compressed springs drive it back in and the projection pushes it out again:
/// the contact chatters and a held fist never comes to rest. Further out the bones have
/// parted; further in the other mesh has moved into the node, a fresh penetration for
/// detection to resolve (holding such nodes let them sink into dents).
const CONTACT_MARGIN: f64 = 0.1e-3;

/// A resting contact is let go once the other mesh has slid this far (m) along the contact
/// plane past the node: the plane is only valid near the point where it was found.
const CONTACT_SLIP: f64 = 0.1e-3;

/// A node moved less than this (m) by a contact projection does not wake its mesh.
const WAKE_DISTANCE: f64 = 1e-7;

/// Most collision substeps per step: enough for a joint to swing its full range in one step.
pub const MAX_COLLISION_SUBSTEPS: u32 = 256;

/// Depth (m) below which a node on another surface counts as touching, not penetrating.
const TOUCHING: f64 = 1e-9;

/// A surface node found inside another mesh.
#[derive(Clone, Copy, Debug)]
struct Contact {
    part: usize,
    node: usize,
    other: usize,
    /// Hand-frame position (m).
    position: DVec3,
    /// The node's own outward normal, hand frame.
    normal: DVec3,
}

fn pulp_spec(length: f64, radius: f64, distal: bool, level: usize) -> EllipsoidSpec {
    let half = if distal { 0.55 } else { 0.48 } * length;
    EllipsoidSpec {
        centre: DVec3::new(if distal { 0.52 } else { 0.5 } * length, -0.9 * radius, 0.0),
        radii: DVec3::new(half, 1.2 * radius, 1.35 * radius),
        rings: 3 * level,
        segments: 6 * level,
        attach_above_y: -0.5 * radius,
    }
}

fn palm_spec(level: usize) -> EllipsoidSpec {
    EllipsoidSpec {
        centre: DVec3::new(0.063, -0.0105, 0.004),
        radii: DVec3::new(0.032, 0.0075, 0.030),
        rings: 6 * level,
        segments: 11 * level,
        attach_above_y: -0.0075,
    }
}

fn mirror(mesh: &mut TissueMesh) {
    for p in mesh.positions.iter_mut().chain(mesh.rest.iter_mut()) {
        p.z = -p.z;
    }
    for t in &mut mesh.triangles {
        t.swap(1, 2);
    }
}

impl TissuePart {
    fn new(bone: Option<usize>, id: Option<BoneId>, mesh: TissueMesh) -> Self {
        let mut normals = Vec::new();
        mesh.surface_normals(&mut normals);
        // The layer must stay inside the mesh: a fraction of the shell gap at its thinnest.
        let thickness = 0.25 * mesh_half_thickness(&mesh);
        let layer = CollisionLayer::new(&mesh, &normals, thickness);
        let pinned = mesh.attached.clone();
        let surface = mesh.surface_count;
        Self {
            bone,
            id,
            layer,
            sleeping: true,
            pinned,
            contact_with: vec![NO_CONTACT; surface],
            contact_plane: vec![(DVec3::ZERO, DVec3::ZERO); surface],
            normals,
            start: Vec::new(),
            last_displacement: 0.0,
            world: Vec::new(),
            world_normals: Vec::new(),
            movable: Vec::new(),
            layer_positions: Vec::new(),
            mesh,
        }
    }
}

impl TissuePart {
    /// Projects the volume back to V₀ moving only the free surface nodes (not attached, not
    /// held on a contact plane), as the paper prescribes.
    /// `h` (s) is the integration step the projection corrects, or 0 to leave the velocities.
    fn restore_free_volume(
        &mut self,
        options: &TissueStepOptions,
        h: f64,
        ws: &mut VolumeWorkspace,
    ) {
        self.movable.clear();
        self.movable
            .extend((0..self.mesh.surface_count).map(|i| !self.pinned[i]));
        restore_volume_and_velocity(
            &mut self.mesh,
            &self.movable,
            options.volume_tolerance,
            options.volume_passes,
            h,
            ws,
        );
    }
}

/// Smallest distance from a surface node to its inner-shell node (m).
fn mesh_half_thickness(mesh: &TissueMesh) -> f64 {
    (0..mesh.surface_count)
        .map(|i| mesh.rest[i].distance(mesh.rest[i + mesh.surface_count]))
        .fold(f64::INFINITY, f64::min)
}

fn pose_of(part: &TissuePart, poses: &[BonePose]) -> BonePose {
    part.bone
        .and_then(|b| poses.get(b).copied())
        .unwrap_or_default()
}

fn interpolate(a: &BonePose, b: &BonePose, s: f64) -> BonePose {
    BonePose {
        rotation: DQuat::slerp(a.rotation, b.rotation, s),
        translation: a.translation.lerp(b.translation, s),
    }
}

/// The rest shape of one tissue mesh, before any mirroring.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TissueShape {
    /// The bone it rides on ([`crate::skeleton::bone_layout`] index), `None` for the palm.
    pub bone: Option<usize>,
    /// Which bone, for display.
    pub id: Option<BoneId>,
    /// Its ellipsoid in the bone frame of a right hand (m).
    pub spec: EllipsoidSpec,
}

/// The tissue meshes `config` asks for, in the order [`TissueSystem::for_hand`] builds them:
/// the phalanx pulps of the enabled digits, then the palm pad. Shapes are for a right hand; a
/// left hand mirrors them through the bone frame's XY plane.
pub fn tissue_shapes(
    model: &HandModel,
    layout: &[BoneId],
    config: &TissueConfig,
) -> Vec<TissueShape> {
    let level = config.resolution.max(1);
    let mut shapes = Vec::new();
    for (index, &id) in layout.iter().enumerate() {
        if let BoneId::Phalanx(digit, s) = id
            && config.digits[digit.index()]
        {
            let d = model.digit(digit);
            let seg = &d.phalanges[s];
            shapes.push(TissueShape {
                bone: Some(index),
                id: Some(id),
                spec: pulp_spec(seg.length, seg.radius, s + 1 == d.phalanges.len(), level),
            });
        }
    }
    if config.palm {
        shapes.push(TissueShape {
            bone: None,
            id: None,
            spec: palm_spec(level),
        });
    }
    shapes
}

impl TissueSystem {
    /// Tissue for `model`, with bones indexed as in `layout` ([`crate::skeleton::bone_layout`]).
    pub fn for_hand(model: &HandModel, layout: &[BoneId], config: &TissueConfig) -> Self {
        let parts = tissue_shapes(model, layout, config)
            .into_iter()
            .map(|shape| {
                let mut mesh = TissueMesh::ellipsoid(&shape.spec, &config.material);
                if model.side == Side::Left {
                    mirror(&mut mesh);
                }
                TissuePart::new(shape.bone, shape.id, mesh)
            })
            .collect();
        Self {
            parts,
            integrator_ws: IntegratorWorkspace::default(),
            volume_ws: VolumeWorkspace::default(),
            mode_scratch: Vec::new(),
            contacts: Vec::new(),
            interpolated: Vec::new(),
            forces: Vec::new(),
        }
    }

    /// Total nodes.
    pub fn node_count(&self) -> usize {
        self.parts.iter().map(|p| p.mesh.node_count()).sum()
    }

    /// Total springs.
    pub fn spring_count(&self) -> usize {
        self.parts.iter().map(|p| p.mesh.springs.len()).sum()
    }

    /// Mechanical energy of all tissue relative to its bones (J): kinetic energy of the node
    /// velocities in the bone frames plus the potential energy of the springs.
    pub fn energy(&self) -> f64 {
        let mut e = 0.0;
        for part in &self.parts {
            let m = &part.mesh;
            for (v, &mass) in m.velocities.iter().zip(&m.masses) {
                e += 0.5 * mass * v.length_squared();
            }
            for s in &m.springs {
                let l = m.positions[s.a as usize].distance(m.positions[s.b as usize]);
                e += 0.5 * s.stiffness * (l - s.rest_length).powi(2);
            }
        }
        e
    }

    /// Wakes every mesh, so the next step integrates them all (for measurements).
    pub fn wake(&mut self) {
        for p in &mut self.parts {
            p.sleeping = false;
        }
    }

    /// Positions of every mesh's surface in the hand frame (m), and their hand-frame normals.
    fn update_world(&mut self, poses: &[BonePose]) {
        for part in &mut self.parts {
            let pose = pose_of(part, poses);
            let n = part.mesh.surface_count;
            // The layer lives in the bone frame: a mesh that did not deform (asleep, or held
            // still) keeps its normals and tree, however its bone moved.
            if part.layer_positions[..] != part.mesh.positions[..n] {
                part.mesh.surface_normals(&mut part.normals);
                part.layer.update(&part.mesh, &part.normals);
                part.layer_positions.clear();
                part.layer_positions
                    .extend_from_slice(&part.mesh.positions[..n]);
            }
            part.world.clear();
            part.world_normals.clear();
            part.world.extend(
                part.mesh.positions[..n]
                    .iter()
                    .map(|&p| pose.transform_point(p)),
            );
            part.world_normals
                .extend(part.normals.iter().map(|&v| pose.rotation * v));
        }
    }

    /// Hand-frame box of a part's prisms (m).
    fn world_box(part: &TissuePart, pose: &BonePose) -> (DVec3, DVec3) {
        let (lo, hi) = part.layer.bounds;
        let mut a = DVec3::splat(f64::INFINITY);
        let mut b = DVec3::splat(f64::NEG_INFINITY);
        for k in 0..8 {
            let c = DVec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            let w = pose.transform_point(c);
            a = a.min(w);
            b = b.max(w);
        }
        (a, b)
    }

    /// Deepest penetration (m) of any surface node into another mesh, the number of
    /// penetrating nodes and the mesh pairs tested; fills `self.contacts`.
    fn detect(&mut self, poses: &[BonePose]) -> (f64, usize, usize) {
        self.contacts.clear();
        let mut deepest: f64 = 0.0;
        let mut pairs = 0;
        let count = self.parts.len();
        for b in 0..count {
            let pb = pose_of(&self.parts[b], poses);
            let bb = Self::world_box(&self.parts[b], &pb);
            let inv = pb.rotation.inverse();
            for a in 0..count {
                if a == b {
                    continue;
                }
                let ba = Self::world_box(&self.parts[a], &pose_of(&self.parts[a], poses));
                if ba.0.cmpgt(bb.1).any() || bb.0.cmpgt(ba.1).any() {
                    continue;
                }
                if a < b {
                    pairs += 1;
                }
                // Nodes of a inside the prisms of b, tested in b's frame.
                let (part_a, part_b) = (&self.parts[a], &self.parts[b]);
                for (i, &w) in part_a.world.iter().enumerate() {
                    let local = inv * (w - pb.translation);
                    // A node on the surface (within 1 nm) touches but does not penetrate.
                    if let Some((depth, _)) = part_b.layer.penetration(local)
                        && depth > TOUCHING
                    {
                        deepest = deepest.max(depth);
                        self.contacts.push(Contact {
                            part: a,
                            node: i,
                            other: b,
                            position: w,
                            normal: part_a.world_normals[i],
                        });
                    }
                }
            }
        }
        (deepest, self.contacts.len(), pairs)
    }

    /// Projects penetrating nodes onto the separating plane of their mesh pair: through the
    /// barycentre of the penetrating nodes of both meshes, perpendicular to their mean normal
    /// (paper §3.3), so the contact flattens on that plane. A node the plane leaves inside the
    /// other mesh (the other surface bulges past the plane between its nodes) goes onto that
    /// surface instead. The nodes are pinned for the rest of the step.
    fn resolve(&mut self, poses: &[BonePose]) {
        let contacts = std::mem::take(&mut self.contacts);
        let key = |c: &Contact| (c.part.min(c.other), c.part.max(c.other));
        let mut done = 0;
        while done < contacts.len() {
            // Contacts are grouped by pair in order of first appearance.
            let pair = key(&contacts[done]);
            let mut centre = DVec3::ZERO;
            let mut normal = DVec3::ZERO;
            let mut n = 0;
            for c in contacts.iter().filter(|c| key(c) == pair) {
                centre += c.position;
                normal += if c.part == pair.0 {
                    c.normal
                } else {
                    -c.normal
                };
                n += 1;
            }
            centre /= n as f64;
            let normal = normal.normalize_or_zero();
            for c in contacts.iter().filter(|c| key(c) == pair) {
                // pair.0 lies on the −normal side of the plane, pair.1 on the +normal side.
                let s = (c.position - centre).dot(normal);
                let wrong_side = if c.part == pair.0 { s > 0.0 } else { s < 0.0 };
                let mut target = if wrong_side {
                    c.position - normal * s
                } else {
                    c.position
                };
                let other_pose = pose_of(&self.parts[c.other], poses);
                let local = other_pose.rotation.inverse() * (target - other_pose.translation);
                if let Some((depth, other_normal)) = self.parts[c.other].layer.penetration(local) {
                    target += other_pose.rotation * other_normal * depth;
                }
                // The other mesh's outward normal here: the plane normal, oriented away from it.
                let outward = if c.part == pair.0 { -normal } else { normal };
                let part = &mut self.parts[c.part];
                let pose = pose_of(part, poses);
                part.mesh.positions[c.node] = pose.rotation.inverse() * (target - pose.translation);
                part.mesh.velocities[c.node] = DVec3::ZERO;
                part.pinned[c.node] = true;
                part.contact_with[c.node] = c.other as u32;
                let inverse = other_pose.rotation.inverse();
                part.contact_plane[c.node] = (
                    inverse * (target - other_pose.translation),
                    inverse * outward,
                );
                if target.distance(part.world[c.node]) > WAKE_DISTANCE {
                    part.sleeping = false;
                }
                part.world[c.node] = target;
            }
            // Move the handled pair's contacts out of the way.
            done += 1;
            while done < contacts.len() && self.handled(&contacts, done, pair, key) {
                done += 1;
            }
        }
        self.contacts = contacts;
    }

    fn handled(
        &self,
        contacts: &[Contact],
        index: usize,
        pair: (usize, usize),
        key: impl Fn(&Contact) -> (usize, usize),
    ) -> bool {
        let k = key(&contacts[index]);
        // A pair is handled if it is the current one or appeared before `index`.
        k == pair || contacts[..index].iter().any(|c| key(c) == k)
    }

    /// Keeps last step's contacts pinned while they still hold: the node lies within
    /// [`CONTACT_MARGIN`] of its contact plane and within [`CONTACT_SLIP`] of where it was put
    /// on it, and, for an awake mesh, its springs press it towards the other mesh. A contact
    /// that no longer holds is released and wakes its mesh.
    fn hold_contacts(&mut self, poses: &[BonePose]) {
        for a in 0..self.parts.len() {
            // A mesh replaced through the public field starts with no contact memory.
            let surface = self.parts[a].mesh.surface_count;
            if self.parts[a].contact_with.len() != surface {
                self.parts[a].contact_with = vec![NO_CONTACT; surface];
                self.parts[a].contact_plane = vec![(DVec3::ZERO, DVec3::ZERO); surface];
            }
            if self.parts[a].contact_with.iter().all(|&c| c == NO_CONTACT) {
                continue;
            }
            let awake = !self.parts[a].sleeping;
            if awake {
                let m = &self.parts[a].mesh;
                self.forces.resize(m.node_count(), DVec3::ZERO);
                spring_forces(m, &m.positions, &m.velocities, &mut self.forces);
            }
            let rotation = pose_of(&self.parts[a], poses).rotation;
            for i in 0..self.parts[a].mesh.surface_count {
                let b = self.parts[a].contact_with[i];
                if b == NO_CONTACT {
                    continue;
                }
                if b as usize >= self.parts.len() {
                    self.parts[a].contact_with[i] = NO_CONTACT;
                    continue;
                }
                let other = &self.parts[b as usize];
                let other_pose = pose_of(other, poses);
                let (point, n) = self.parts[a].contact_plane[i];
                let local = other_pose.rotation.inverse()
                    * (self.parts[a].world[i] - other_pose.translation);
                // The plane rides on the other bone: the gap opens as the bones part, and the
                // plane stops being the other surface as it slides away.
                let offset = local - point;
                let gap = offset.dot(n);
                let touching =
                    gap.abs() <= CONTACT_MARGIN && (offset - n * gap).length() <= CONTACT_SLIP;
                // Held, all three coordinates (the paper's pinning: the contact sticks),
                // while the springs press the node into the other mesh.
                let pressed =
                    !awake || (rotation * self.forces[i]).dot(other_pose.rotation * n) <= 0.0;
                let part = &mut self.parts[a];
                if touching && pressed {
                    part.pinned[i] = true;
                    part.mesh.velocities[i] = DVec3::ZERO;
                } else {
                    part.contact_with[i] = NO_CONTACT;
                    part.sleeping = false;
                }
            }
        }
    }

    /// One step of `dt` (s) from the bone poses `previous` to `poses` (hand frame, in
    /// [`crate::skeleton::bone_layout`] order).
    pub fn step(
        &mut self,
        previous: &[BonePose],
        poses: &[BonePose],
        dt: f64,
        options: &TissueStepOptions,
    ) -> TissueStepStats {
        let mut stats = TissueStepStats::default();
        // Substep the collision so that no surface node moves more than its layer thickness.
        let mut ratio: f64 = 1.0;
        for part in &self.parts {
            let (a, b) = (pose_of(part, previous), pose_of(part, poses));
            let reach = part
                .layer
                .bounds
                .0
                .length()
                .max(part.layer.bounds.1.length());
            let angle = (a.rotation.inverse() * b.rotation).to_axis_angle().1.abs();
            let rigid = (b.translation - a.translation).length() + angle * reach;
            // Deformation this step is bounded by the last step's: tissue moves smoothly at the
            // scale of a step, its fast modes only jitter in place.
            let deform = if part.sleeping {
                0.0
            } else {
                part.last_displacement
            };
            ratio = ratio.max((rigid + deform) / part.layer.thickness);
        }
        let collision_substeps = (ratio.ceil() as u32).clamp(1, MAX_COLLISION_SUBSTEPS);
        stats.collision_substeps = collision_substeps;
        let h = dt / collision_substeps as f64;
        for part in &mut self.parts {
            // Re-assert the attachment: a contact may have pushed an attached node last step.
            for (i, &a) in part.mesh.attached.iter().enumerate() {
                if a && part.mesh.positions[i] != part.mesh.rest[i] {
                    part.mesh.positions[i] = part.mesh.rest[i];
                    part.sleeping = false;
                }
            }
            part.start.clone_from(&part.mesh.positions);
        }
        let mut interpolated = std::mem::take(&mut self.interpolated);
        interpolated.clear();
        interpolated.extend_from_slice(poses);
        for s in 1..=collision_substeps {
            let t = s as f64 / collision_substeps as f64;
            for (k, p) in interpolated.iter_mut().enumerate() {
                *p = match previous.get(k) {
                    Some(a) => interpolate(a, &poses[k], t),
                    None => poses[k],
                };
            }
            let start = std::time::Instant::now();
            for part in &mut self.parts {
                part.pinned.clone_from(&part.mesh.attached);
            }
            self.update_world(&interpolated);
            self.hold_contacts(&interpolated);
            for pass in 0..options.collision_passes.max(1) {
                let (deepest, contacts, pairs) = self.detect(&interpolated);
                if pass == 0 {
                    stats.max_penetration_before = stats.max_penetration_before.max(deepest);
                    stats.contacts = stats.contacts.max(contacts);
                    stats.pairs_tested = stats.pairs_tested.max(pairs);
                }
                if contacts == 0 {
                    break;
                }
                self.resolve(&interpolated);
            }
            stats.collision_us += start.elapsed().as_secs_f64() * 1e6;

            let start = std::time::Instant::now();
            for part in &mut self.parts {
                if part.sleeping {
                    continue;
                }
                let steps = if options.substeps > 0 {
                    options.substeps
                } else {
                    let (w2, g) = stiffest_mode(&part.mesh, &mut self.mode_scratch);
                    let stable = options.integrator.stable_step(w2, g);
                    ((h / stable).ceil() as u32).max(1)
                };
                stats.integration_substeps = stats.integration_substeps.max(steps);
                let hs = h / steps as f64;
                for _ in 0..steps {
                    substep(
                        &mut part.mesh,
                        &part.pinned,
                        options.integrator,
                        hs,
                        &mut self.integrator_ws,
                    );
                }
                part.restore_free_volume(options, h, &mut self.volume_ws);
                stats.nodes_integrated += part.mesh.node_count();
                // Resting contacts are held by `hold_contacts`, so a mesh pressed against
                // another may sleep too: it wakes when a contact moves it or lets it go. It
                // sleeps only at its rest volume, which nothing restores while it sleeps.
                let moving = part
                    .mesh
                    .velocities
                    .iter()
                    .any(|v| v.length() > options.sleep_speed);
                if !moving && part.mesh.volume_error() < options.volume_tolerance {
                    part.sleeping = true;
                }
            }
            stats.deformation_us += start.elapsed().as_secs_f64() * 1e6;
        }
        self.interpolated = interpolated;
        // Deformation and the volume projection move free nodes near a contact; project once
        // more so the step ends without interpenetration.
        self.update_world(poses);
        let mut after = 0.0;
        for _ in 0..options.collision_passes.max(1) {
            let (deepest, contacts, _) = self.detect(poses);
            after = deepest;
            if contacts == 0 {
                break;
            }
            self.resolve(poses);
            // This projection answers the contact projection, not an integration step: it
            // changes no velocity.
            for part in self.parts.iter_mut().filter(|p| !p.sleeping) {
                part.restore_free_volume(options, 0.0, &mut self.volume_ws);
            }
            self.update_world(poses);
            after = self.detect(poses).0;
        }
        for _ in 0..options.collision_passes.max(1) {
            if after <= 0.0 {
                break;
            }
            // Last projections without volume correction: contacts win over volume.
            self.resolve(poses);
            self.update_world(poses);
            after = self.detect(poses).0;
        }
        stats.max_penetration_after = after;
        for part in &mut self.parts {
            part.last_displacement = part
                .mesh
                .positions
                .iter()
                .zip(&part.start)
                .map(|(a, b)| a.distance(*b))
                .fold(0.0, f64::max);
        }
        stats.max_volume_error = self
            .parts
            .iter()
            .map(|p| p.mesh.volume_error())
            .fold(0.0, f64::max);
        stats
    }
}
