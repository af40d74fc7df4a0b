//! The scenario file format (RON) shared by the runner (`simulate`) and the viewer's
//! `--scenario`: timed keyframes of tendon forces, presets or library poses, settings, and
//! rigid objects moved along paths in the hand frame.

#![allow(dead_code)] // each example uses the part it needs

use std::collections::BTreeMap;

use bevy_hand::anatomy::{Digit, HandModel, Side, TendonKind, WristTendon};
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::{ForceTable, PoseLibrary, Preset, WristForces};
use bevy_hand::tissue::{
    CollisionSchedule, ContactModel, Integrator, TissueConfig, TissueStepOptions,
};
use serde::Deserialize;

use super::rng::Rng;

/// One timed change of the tendon forces.
#[derive(Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct Keyframe {
    /// When the transition starts (s).
    pub time: f64,
    /// A named pose...
    #[serde(default)]
    pub preset: Option<Preset>,
    /// ...or explicit forces (N), by digit and tendon name (`{Index: {Fdp: 3.0, Fds: 2.0}}`,
    /// tendons left out pull nothing) or as the positional table `[digit][tendon]`...
    #[serde(default)]
    pub forces: Option<ForcesSpec>,
    /// ...or a pose of `assets/poses/library.poses.ron` by name: its joint angles become the
    /// hand's targets (the inverse finds the forces), moved to linearly from the angles at the
    /// keyframe over the transition.
    #[serde(default)]
    pub pose: Option<String>,
    /// With `preset` or `forces`: the wrist's tendon forces (N) by name (`{Fcr: 20.0}`);
    /// left out, the wrist keeps its forces.
    #[serde(default)]
    pub wrist: Option<BTreeMap<WristTendon, f64>>,
    /// Transition duration (s).
    #[serde(default)]
    pub transition: f64,
}

/// A keyframe's forces (N): named, which survives new tendons in the model, or positional.
#[derive(Deserialize, Clone)]
#[serde(untagged)]
pub enum ForcesSpec {
    Named(BTreeMap<Digit, BTreeMap<TendonKind, f64>>),
    Table(Box<ForceTable>),
}

impl Keyframe {
    /// The wrist's forces (N) this keyframe sets, if any.
    pub fn wrist_forces(&self) -> Option<WristForces> {
        self.wrist.as_ref().map(|named| {
            let mut f = WristForces::default();
            for (tendon, v) in named {
                f[tendon.index()] = *v;
            }
            f
        })
    }
}

impl ForcesSpec {
    pub fn table(&self) -> ForceTable {
        match self {
            ForcesSpec::Table(t) => **t,
            ForcesSpec::Named(named) => {
                let mut t = ForceTable::default();
                for (digit, tendons) in named {
                    for (tendon, f) in tendons {
                        t[digit.index()][tendon.index()] = *f;
                    }
                }
                t
            }
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Settings {
    pub integrator: Integrator,
    /// How collision and deformation are scheduled in a tissue step.
    pub schedule: CollisionSchedule,
    /// How resting contacts hold their nodes.
    pub contact_model: ContactModel,
    /// Integration substeps per collision substep; 0 = automatic.
    pub substeps: u32,
    /// Most volume projection passes per step.
    pub volume_passes: u32,
    /// Tissue resolution level (1 = the paper's ~700 nodes).
    pub resolution: usize,
    /// Soft tissue on or off.
    pub tissue: bool,
    /// Tissue on the palm.
    pub palm: bool,
    /// Every inner-shell node held by the bone.
    pub inner_shell_attached: bool,
    /// Tissue per digit, thumb first.
    pub digits: [bool; 5],
    /// The skin on or off.
    pub skin: bool,
    /// Skin triangle budget.
    pub skin_triangles: usize,
    /// The tissue's contacts act on the joints (`HandOptions::reaction`).
    pub reaction: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            integrator: Integrator::default(),
            schedule: CollisionSchedule::default(),
            contact_model: ContactModel::default(),
            substeps: 0,
            volume_passes: TissueStepOptions::default().volume_passes,
            resolution: 1,
            tissue: true,
            palm: true,
            inner_shell_attached: false,
            digits: [true; 5],
            skin: true,
            skin_triangles: 2000,
            reaction: true,
        }
    }
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ModelOverrides {
    pub side: Option<Side>,
    /// Hand length and breadth (m) to scale the generic hand to.
    pub hand_length: Option<f64>,
    pub hand_breadth: Option<f64>,
}

impl ModelOverrides {
    /// The generic hand scaled and sided as asked, or an error naming the field.
    pub fn model(&self) -> Result<HandModel, String> {
        let mut model = HandModel::generic();
        match (self.hand_length, self.hand_breadth) {
            (Some(l), Some(b)) => model = model.scaled(l, b).map_err(|e| format!("model: {e}"))?,
            (None, None) => {}
            (l, b) => {
                return Err(format!(
                    "model: hand_length = {l:?} and hand_breadth = {b:?}: give both to scale \
                     the hand, or neither"
                ));
            }
        }
        if let Some(side) = self.side {
            model.side = side;
        }
        Ok(model)
    }
}

impl Settings {
    /// The tissue these settings ask for, of the default material.
    pub fn tissue_config(&self) -> TissueConfig {
        TissueConfig {
            resolution: self.resolution,
            digits: self.digits,
            palm: self.palm,
            inner_shell_attached: self.inner_shell_attached,
            ..Default::default()
        }
    }

    /// The tissue step these settings ask for.
    pub fn step_options(&self) -> TissueStepOptions {
        TissueStepOptions {
            integrator: self.integrator,
            substeps: self.substeps,
            volume_passes: self.volume_passes,
            schedule: self.schedule,
            contact_model: self.contact_model,
            ..Default::default()
        }
    }
}

/// Random keyframes, so a long animation stays a short file: from `start` to the end, every
/// `every` seconds a new target with every tendon of every digit uniform in [0, `max_force`],
/// reached over `transition` seconds. Seeded, so a run repeats exactly.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomForces {
    pub seed: u64,
    /// Largest force of one tendon (N).
    pub max_force: f64,
    /// Time between targets (s); the step δ gives a new target every step.
    pub every: f64,
    /// Duration of each transition (s); 0 jumps.
    #[serde(default)]
    pub transition: f64,
    /// When the first target comes (s).
    #[serde(default)]
    pub start: f64,
    /// Largest force of one wrist tendon (N); 0 (the default) leaves the wrist alone and
    /// draws no numbers for it, so older scenarios repeat exactly.
    #[serde(default)]
    pub wrist_max_force: f64,
}

impl RandomForces {
    pub fn keyframes(&self, model: &HandModel, duration: f64) -> Result<Vec<Keyframe>, String> {
        for (field, value, ok) in [
            ("max_force", self.max_force, self.max_force >= 0.0),
            ("every", self.every, self.every > 0.0),
            ("transition", self.transition, self.transition >= 0.0),
            ("start", self.start, self.start >= 0.0),
            (
                "wrist_max_force",
                self.wrist_max_force,
                self.wrist_max_force >= 0.0,
            ),
        ] {
            if !(value.is_finite() && ok) {
                return Err(format!("random.{field} = {value} is out of range"));
            }
        }
        let mut rng = Rng::new(self.seed);
        let mut out = Vec::new();
        let mut k = 0;
        loop {
            let time = self.start + k as f64 * self.every;
            if time >= duration {
                return Ok(out);
            }
            let mut forces = ForceTable::default();
            for d in &model.digits {
                for t in &d.tendons {
                    forces[d.digit.index()][t.kind.index()] = self.max_force * rng.unit();
                }
            }
            let wrist = (self.wrist_max_force > 0.0 && model.wrist.is_some()).then(|| {
                WristTendon::ALL
                    .iter()
                    .map(|&t| (t, self.wrist_max_force * rng.unit()))
                    .collect()
            });
            out.push(Keyframe {
                time,
                preset: None,
                forces: Some(ForcesSpec::Table(Box::new(forces))),
                pose: None,
                wrist,
                transition: self.transition,
            });
            k += 1;
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Simulated time (s).
    pub duration: f64,
    /// Fixed step δ (s).
    #[serde(default = "default_dt")]
    pub dt: f64,
    #[serde(default)]
    pub model: ModelOverrides,
    #[serde(default)]
    pub settings: Settings,
    #[serde(default)]
    pub keyframes: Vec<Keyframe>,
    /// Random keyframes, added to the listed ones.
    #[serde(default)]
    pub random: Option<RandomForces>,
    /// Rigid objects moved along paths, for the tissue to touch.
    #[serde(default)]
    pub objects: Vec<ObjectSpec>,
    /// A second hand whose tissue touches the first's; the first hand's frame is the world.
    #[serde(default)]
    pub second_hand: Option<SecondHand>,
}

/// The second hand of a two-hand scenario: its side, its frame in the first hand's, and its
/// own keyframes. It takes the first hand's size and settings.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SecondHand {
    /// Left unless given.
    #[serde(default = "left")]
    pub side: Side,
    /// Where its hand frame's origin sits in the first hand's frame (m).
    pub translation: [f64; 3],
    /// Its frame's orientation in the first hand's, as a rotation vector (rad): axis times
    /// angle. `(3.14159, 0, 0)` turns a hand palm up under a palm-down one.
    #[serde(default)]
    pub rotation: (f64, f64, f64),
    /// Its tendon forces, presets or poses over time, as the first hand's.
    #[serde(default)]
    pub keyframes: Vec<Keyframe>,
    /// Random keyframes, added to its listed ones.
    #[serde(default)]
    pub random: Option<RandomForces>,
}

fn left() -> Side {
    Side::Left
}

impl SecondHand {
    /// Its frame in the first hand's, or an error naming the field that is not finite.
    pub fn root(&self) -> Result<bevy_hand::skeleton::BonePose, String> {
        let (x, y, z) = self.rotation;
        if !(x.is_finite() && y.is_finite() && z.is_finite()) {
            return Err(format!(
                "second_hand.rotation = ({x}, {y}, {z}) is not finite"
            ));
        }
        if self.translation.iter().any(|v| !v.is_finite()) {
            return Err(format!(
                "second_hand.translation = {:?} is not finite",
                self.translation
            ));
        }
        Ok(bevy_hand::skeleton::BonePose {
            rotation: glam::DQuat::from_scaled_axis(glam::DVec3::new(x, y, z)),
            translation: glam::DVec3::from_array(self.translation),
        })
    }
}

/// A rigid object of a scenario: a shape moved along a path in the hand frame.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    pub shape: ShapeSpec,
    /// `(time s, [x, y, z] m)` keyframes of its centre, linear in between, held before the
    /// first and after the last.
    pub path: Vec<(f64, [f64; 3])>,
    /// `(static, kinetic)` friction coefficients; skin's by default.
    #[serde(default)]
    pub friction: Option<(f64, f64)>,
    /// Its orientation as a rotation vector (rad, hand frame): axis times angle. A cylinder
    /// or capsule's axis is its local Y.
    #[serde(default)]
    pub rotation: (f64, f64, f64),
}

/// Shapes a scenario can give an object (m).
#[derive(Deserialize, Clone, Copy)]
pub enum ShapeSpec {
    /// Radius.
    Ball(f64),
    /// Half extents.
    Cuboid(f64, f64, f64),
    /// Half height along Y, radius.
    Capsule(f64, f64),
    /// Half height along Y, radius.
    Cylinder(f64, f64),
    /// Outward normal: the solid is the other side of the plane through the centre.
    HalfSpace(f64, f64, f64),
}

impl ShapeSpec {
    pub fn shape(self) -> parry3d::shape::SharedShape {
        use parry3d::shape::SharedShape;
        let f = |v: f64| v as f32;
        match self {
            ShapeSpec::Ball(r) => SharedShape::ball(f(r)),
            ShapeSpec::Cuboid(x, y, z) => SharedShape::cuboid(f(x), f(y), f(z)),
            ShapeSpec::Capsule(h, r) => SharedShape::capsule_y(f(h), f(r)),
            ShapeSpec::Cylinder(h, r) => SharedShape::cylinder(f(h), f(r)),
            ShapeSpec::HalfSpace(x, y, z) => {
                SharedShape::halfspace(parry3d::math::Vector::new(f(x), f(y), f(z)).normalize())
            }
        }
    }
}

impl ObjectSpec {
    /// Its centre at time `t` (s).
    pub fn centre(&self, t: f64) -> glam::DVec3 {
        let p = |k: usize| glam::DVec3::from_array(self.path[k].1);
        let last = self.path.len() - 1;
        if t <= self.path[0].0 {
            return p(0);
        }
        for k in 0..last {
            let (t0, t1) = (self.path[k].0, self.path[k + 1].0);
            if t <= t1 {
                let s = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
                return p(k).lerp(p(k + 1), s);
            }
        }
        p(last)
    }

    /// Its pose at time `t` (s): its orientation, its centre on the path.
    pub fn pose(&self, t: f64) -> bevy_hand::skeleton::BonePose {
        bevy_hand::skeleton::BonePose {
            rotation: glam::DQuat::from_scaled_axis(glam::DVec3::from(self.rotation)),
            translation: self.centre(t),
        }
    }

    /// The object `objects[index]` describes, at its start, or an error naming the field.
    pub fn object(&self, index: usize) -> Result<bevy_hand::contact::ContactObject, String> {
        self.validate(index)?;
        let mut object = bevy_hand::contact::ContactObject::new(self.shape.shape(), self.pose(0.0))
            .map_err(|e| format!("objects[{index}]: {e}"))?;
        if let Some((st, kin)) = self.friction {
            object
                .set_friction(bevy_hand::contact::Friction {
                    static_coefficient: st,
                    dynamic_coefficient: kin,
                })
                .map_err(|e| format!("objects[{index}]: {e}"))?;
        }
        Ok(object)
    }

    /// The path must be non-empty, finite and in time order.
    pub fn validate(&self, index: usize) -> Result<(), String> {
        if self.path.is_empty() {
            return Err(format!(
                "objects[{index}].path: give at least one (time, centre)"
            ));
        }
        let (x, y, z) = self.rotation;
        if !(x.is_finite() && y.is_finite() && z.is_finite()) {
            return Err(format!("objects[{index}].rotation: not finite"));
        }
        for (k, (t, c)) in self.path.iter().enumerate() {
            if !t.is_finite() || c.iter().any(|v| !v.is_finite()) {
                return Err(format!("objects[{index}].path[{k}]: not finite"));
            }
            if k > 0 && *t < self.path[k - 1].0 {
                return Err(format!(
                    "objects[{index}].path[{k}]: time {t} s before the one above"
                ));
            }
        }
        Ok(())
    }
}

/// A hand's keyframes in time order: the `listed` ones and those `random` draws for `model`
/// over `duration` (s).
pub fn timeline(
    listed: &[Keyframe],
    random: Option<&RandomForces>,
    model: &HandModel,
    duration: f64,
) -> Result<Vec<Keyframe>, String> {
    let mut keyframes = listed.to_vec();
    if let Some(r) = random {
        keyframes.extend(r.keyframes(model, duration)?);
    }
    keyframes.sort_by(|a, b| a.time.total_cmp(&b.time));
    Ok(keyframes)
}

/// The pose library, read once, for keyframes that name a pose.
fn library() -> Result<&'static PoseLibrary, String> {
    static LIBRARY: std::sync::OnceLock<Result<PoseLibrary, String>> = std::sync::OnceLock::new();
    LIBRARY
        .get_or_init(|| {
            let file = "assets/poses/library.poses.ron";
            let text = std::fs::read_to_string(file).map_err(|e| format!("{file}: {e}"))?;
            PoseLibrary::from_ron(&text).map_err(|e| format!("{file}: {e}"))
        })
        .as_ref()
        .map_err(Clone::clone)
}

/// Applies to `sim` the keyframes from `*next` on that are due by `time` (s), as the runner
/// steps them: a preset or forces retarget the drive, a pose becomes joint targets. An
/// error names the keyframe as `{field}[k]`.
pub fn apply_due(
    sim: &mut HandSimulation,
    keyframes: &[Keyframe],
    next: &mut usize,
    time: f64,
    field: &str,
) -> Result<(), String> {
    while *next < keyframes.len() && keyframes[*next].time <= time + 1e-12 {
        let k = &keyframes[*next];
        let at = format!("{field}[{next}]");
        let target = match (k.preset, &k.forces, &k.pose) {
            (Some(p), None, None) => Some(p.forces()),
            (None, Some(f), None) => Some(f.table()),
            (None, None, Some(name)) => {
                let pose = library()?
                    .get(name)
                    .ok_or_else(|| format!("{at}: no pose {name:?}"))?;
                let to = pose.targets().map_err(|e| format!("{at}: {e}"))?;
                sim.move_to_targets(to, k.transition)
                    .map_err(|e| format!("{at}: {e}"))?;
                None
            }
            _ => return Err(format!("{at}: give exactly one of preset, forces or pose")),
        };
        if let Some(target) = target {
            sim.set_targets(None).ok();
            let wrist = k.wrist_forces().unwrap_or(*sim.drive.wrist_target());
            sim.drive
                .retarget_with_wrist(&target, &wrist, k.transition)
                .map_err(|e| format!("{at}: {e}"))?;
        }
        *next += 1;
    }
    Ok(())
}

fn default_dt() -> f64 {
    0.01
}
