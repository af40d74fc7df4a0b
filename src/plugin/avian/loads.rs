//! The hands' loads on avian's dynamic bodies, as a force and torque linearly implicit in
//! the load's stiffness and damping.

use avian3d::prelude::{
    ColliderOf, CollisionLayers, ComputedAngularInertia, ComputedMass, Forces, Gravity,
    GravityScale, Physics, Position, ReadRigidBodyForces, RigidBody, WriteRigidBodyForces,
};

use bevy::prelude::*;

use super::super::objects::HandObjectLoad;
use super::shared::{HandAvianFrame, physics_step};

/// How the hands and avian's world act on each other.
#[derive(Resource, Clone, Copy, Debug, Reflect)]
#[reflect(Resource)]
pub struct HandAvianSettings {
    /// Apply the hands' [`HandObjectLoad`] (the tissue's and the bones' push) to dynamic
    /// bodies each avian step, linearly implicit in the load's stiffness: `m Δv = h (F −
    /// (k h + c) v_rel + G) / (1 + k h²/m + c h/m)` (the module's `apply_hand_loads`). On by
    /// default: it is what holds a pinched cube, which the bones' capsules (inside the bones'
    /// clearance) barely touch, and what makes a ball dropped into the cupped hand stop
    /// rolling. Off, bodies meet only the capsules; the load is reported, not applied.
    pub apply_tissue_loads: bool,
    /// [`HandSettings::gravity`](crate::plugin::HandSettings::gravity) follows avian's
    /// `Gravity` whenever that changes (the module's `gravity_from_avian`). On by default; off,
    /// the hands keep their own gravity (weightless soft bodies in a falling world).
    pub follow_gravity: bool,
    /// The hands' collision layers (avian's `CollisionLayers`): a collider is an object for the
    /// hands only if its layers interact with these (one without any has avian's default),
    /// and the bones' capsules carry them. Avian's default, which meets every collider that
    /// has not been filtered away from its default layer.
    pub layers: CollisionLayers,
    /// avian's contact impulses on the bones' capsules reach the joints: averaged over each
    /// hand step, they are forces on the phalanges the next equilibrium balances (the
    /// module's `capsule_loads_to_hands`), so a body that strikes a finger moves it. On by
    /// default; off, the capsules push avian's bodies and take nothing back.
    pub capsule_reaction: bool,
    /// At startup, avian's fixed clock (`Time<Fixed>`) is set to step at the hands' δ
    /// (100 Hz by default; the module's `step_avian_with_hands`), so each avian step follows
    /// one hand step and reads the loads that step measured. On by default: at Bevy's 64 Hz
    /// against the hands' 100 Hz, the loads are sampled and held across the two clocks, and an
    /// object carried 30 cm in 1 s slips several times further, a pinched cube out of the
    /// pinch (`docs/model.md`, Grasps). Off, avian keeps
    /// the rate the App gives it (each avian step costs the same either way; at 100 Hz there
    /// are 1.56 times as many as at 64 Hz). Without the hands' own clock (a
    /// [`HandPlugin::new`](crate::plugin::HandPlugin::new) schedule) nothing is changed.
    pub step_avian_with_hands: bool,
}

impl Default for HandAvianSettings {
    fn default() -> Self {
        Self {
            apply_tissue_loads: true,
            follow_gravity: true,
            layers: CollisionLayers::DEFAULT,
            capsule_reaction: true,
            step_avian_with_hands: true,
        }
    }
}

/// At startup, with [`HandAvianSettings::step_avian_with_hands`]: avian's fixed clock set to
/// the hands' δ, so that the two step together.
pub(crate) fn step_avian_with_hands(
    settings: Res<HandAvianSettings>,
    hands: Option<Res<Time<crate::plugin::HandClock>>>,
    mut fixed: ResMut<Time<Fixed>>,
) {
    let Some(hands) = hands else {
        return;
    };
    let timestep = hands.context().timestep;
    if settings.step_avian_with_hands && !timestep.is_zero() && fixed.timestep() != timestep {
        fixed.set_timestep(timestep);
    }
}

/// What [`apply_hand_loads`] reads of a body: its kind, mass, inertia, velocities, gravity
/// scale and the forces it takes.
type LoadedBody = (
    &'static RigidBody,
    &'static ComputedMass,
    &'static ComputedAngularInertia,
    Option<&'static GravityScale>,
    &'static Position,
    Forces,
);

/// Applies each collider's [`HandObjectLoad`] to its dynamic body for this avian step of
/// `h` (s): the tissue's and the bones' push (the capsules, inside the bones' clearance,
/// are only the hard stop behind them), as a force at the collider's origin and a torque.
///
/// The load was measured at the last hand step and grows by its
/// [`stiffness`](HandObjectLoad::stiffness) `k` as the body moves into the hand. Applied as
/// it is, explicitly, the step is stable only while `k h² / m < 4` — 160 N/m for a 10 g cube
/// at avian's 64 Hz, where a fingertip's contacts are 10³–10⁴ N/m — and it threw a 50 g ball
/// dropped onto the palm at 7.8 m/s. So the body's velocity change is taken linearly
/// implicit (backward Euler in the load's stiffness and the tissue's
/// [`damping`](HandObjectLoad::damping) `c`, for the body's own mass `m`):
///
/// `m Δv = h (F − (k h + c) v_rel + G) / (1 + k h²/m + c h/m)`, with `G` the body's weight
/// and `v_rel` its velocity relative to the hand's frame; the force applied is that less
/// `G`, which avian adds itself (`implicit_hand_force`). At rest it is exactly the measured `F` (where `F = −G` the
/// body is held); moving, it is damped (for a linear contact of true stiffness `k₀` and no
/// sampling lag the step is stable while `k₀ < 2k + 4m/h²`, derived, not measured; the
/// sample-and-hold between the two clocks is outside that argument). The torque
/// likewise, with the rotational stiffness and the body's smallest principal inertia
/// (kg·m²). `k` is an upper bound (the node springs' sum), so the damping is conservative
/// (a 50 g ball dropped on the palm is not thrown: `tests/avian.rs`), but a body the hand
/// pushes on unbalanced yields at `|F + G| / k h`, where free it would be squeezed out (the
/// palm-down hold of `tests/avian.rs` creeps about 0.5 mm/s with the bones' push carrying
/// friction and this step taking the damping's share of the weight out too).
pub(crate) fn apply_hand_loads(
    time: Res<Time>,
    physics: Option<Res<Time<Physics>>>,
    settings: Res<HandAvianSettings>,
    gravity: Option<Res<Gravity>>,
    loads: Query<(
        Entity,
        &HandObjectLoad,
        &GlobalTransform,
        Option<&ColliderOf>,
    )>,
    frames: Query<&HandAvianFrame>,
    mut bodies: Query<LoadedBody>,
) {
    let h = physics_step(&time, physics.as_deref());
    if !settings.apply_tissue_loads || h <= 0.0 {
        return;
    }
    let g = gravity.map_or(Vec3::ZERO, |g| g.0);
    for (entity, load, transform, body) in &loads {
        if load.contacts == 0 && load.force == Vec3::ZERO && load.torque == Vec3::ZERO {
            continue;
        }
        let body = body.map_or(entity, |b| b.body);
        let Ok((kind, mass, inertia, scale, position, mut forces)) = bodies.get_mut(body) else {
            continue;
        };
        let (m, inertia) = (mass.value(), inertia.value().diagonal().min_element());
        let usable = kind.is_dynamic()
            && load.force.is_finite()
            && load.torque.is_finite()
            && m.is_finite()
            && m > 0.0
            && inertia.is_finite()
            && inertia > 0.0;
        if !usable {
            continue;
        }
        // A root collider's origin is the body's, where avian's step left it: its
        // `GlobalTransform` is moved on to the hands' step time (`bodies_to_global_transforms`).
        let at = if body == entity {
            position.0
        } else {
            transform.translation()
        };
        let frame = load.hand.and_then(|hand| frames.get(hand).ok());
        let (hand_v, hand_w) = frame.map_or((Vec3::ZERO, Vec3::ZERO), |f| {
            (f.velocity_at(at, h), f.angular_velocity(h))
        });
        let v_rel = forces.velocity_at_point(at) - hand_v;
        let w_rel = forces.angular_velocity() - hand_w;
        let weight = g * scale.map_or(1.0, |s| s.0) * m;
        let force = implicit_hand_force(load, m, h, v_rel, weight);
        let kr = load.rotational_stiffness.max(0.0);
        let torque = (load.torque - kr * h * w_rel) / (1.0 + kr * h * h / inertia);
        if force.is_finite() && torque.is_finite() {
            forces.apply_force_at_point(force, at);
            forces.apply_torque(torque);
        }
    }
}

/// The force (N) to apply to a body of mass `m` (kg) for an avian step of `h` (s) so that its
/// velocity change is the linearly implicit one under the hand's `load`, at velocity `v_rel`
/// (m/s) relative to the hand, with its weight `weight` (N) left to avian:
/// `m Δv = h (F + G − (k h + c) v_rel) / (1 + α + β)`, `α = k h²/m`, `β = c h/m`, so the
/// applied force is that less `G`: `(F − (k h + c) v_rel − (α + β) G) / (1 + α + β)`.
fn implicit_hand_force(load: &HandObjectLoad, m: f32, h: f32, v_rel: Vec3, weight: Vec3) -> Vec3 {
    let k = load.stiffness.max(0.0);
    let c = load.damping.max(0.0);
    let (alpha, beta) = (k * h * h / m, c * h / m);
    (load.force - (k * h + c) * v_rel - (alpha + beta) * weight) / (1.0 + alpha + beta)
}

#[cfg(test)]
mod tests {
    use super::*;

    const M: f32 = 0.01;
    const H: f32 = 1.0 / 64.0;

    fn load(force: Vec3, stiffness: f32, damping: f32) -> HandObjectLoad {
        HandObjectLoad {
            force,
            stiffness,
            damping,
            contacts: 1,
            ..Default::default()
        }
    }

    #[test]
    fn a_body_the_hand_holds_against_its_weight_feels_no_net_force() {
        // With the damping's share of the weight left out, a held body would creep along its
        // weight at β G / (k h + c), for a 10 g cube with 4 N·s/m of tissue damping as if it
        // weighed 7× more.
        let weight = Vec3::new(0.0, -9.81 * M, 0.0);
        for (k, c) in [(0.0, 0.0), (3e4, 0.0), (0.0, 4.0), (3e4, 4.0)] {
            let f = implicit_hand_force(&load(-weight, k, c), M, H, Vec3::ZERO, weight);
            assert!(
                (f + weight).length() < 1e-6,
                "k {k} c {c}: net {:?} N",
                f + weight
            );
        }
    }

    #[test]
    fn the_velocity_change_is_backward_euler_in_the_load_s_stiffness_and_damping() {
        let weight = Vec3::new(0.0, -9.81 * M, 0.0);
        let (k, c) = (2e3, 3.0);
        let (force, v) = (Vec3::new(0.3, 0.2, -0.1), Vec3::new(0.05, -0.02, 0.01));
        let f = implicit_hand_force(&load(force, k, c), M, H, v, weight);
        let dv = (f + weight) * H / M;
        // m (v' − v) = h (F − k h v' − c v' + G), solved for v'.
        let v_next = v + dv;
        let residual = M * (v_next - v) - H * (force - k * H * v_next - c * v_next + weight);
        assert!(residual.length() < 1e-7, "{residual:?}");
        // Without stiffness or damping the load is applied as it is.
        let free = implicit_hand_force(&load(force, 0.0, 0.0), M, H, v, weight);
        assert!((free - force).length() < 1e-7);
    }
}
