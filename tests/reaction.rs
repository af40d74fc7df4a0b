//! The tissue's reaction on the joints: contact torques are the virtual work of the contact
//! forces (Jᵀf), the staggered coupling of equilibrium and contacts converges to the exact
//! balance of tendons, joint stiffness and contact, rigid objects stop the bones, and a power
//! grasp of a fixed 60 mm ball stops short of the fist's limits within the suite's bounds
//! (penetration ≤ 0.05 mm, volume error ≤ 1e-3).

use bevy_hand::anatomy::{Digit, DofKind, HandModel, TendonKind};
use bevy_hand::contact::ContactObject;
use bevy_hand::simulation::reaction::BONE_CLEARANCE;
use bevy_hand::simulation::{HandSimulation, WAKE_ANGLE};
use bevy_hand::skeleton::{
    AngleTable, BonePose, DigitLoad, ForceTable, MAX_DOFS, SolverOptions, digit_angles,
    digit_kinematics, solve_loaded_hand,
};
use bevy_hand::tissue::{TissueConfig, TissueStepOptions};
use glam::{DQuat, DVec3};
use parry3d::shape::SharedShape;

fn segments(model: &HandModel, digit: Digit) -> Vec<usize> {
    model.digit(digit).dofs.iter().map(|d| d.segment).collect()
}

/// A point fixed on phalanx `segment` (its local frame), in the hand frame at `angles`.
fn body_point(
    model: &HandModel,
    digit: Digit,
    angles: &[f64; MAX_DOFS],
    s: usize,
    local: DVec3,
) -> DVec3 {
    digit_kinematics(model.digit(digit), angles).bones[1 + s].transform_point(local)
}

#[test]
fn contact_torque_is_the_virtual_work_of_the_force() {
    let model = HandModel::generic();
    let digit = Digit::Index;
    let d = model.digit(digit);
    let angles = [0.4, 0.1, 0.6, 0.3];
    let local = DVec3::new(0.01, -0.006, 0.002);
    let force = DVec3::new(-0.3, 1.2, 0.4);
    for s in 0..3 {
        let mut load = DigitLoad {
            at: angles,
            ..Default::default()
        };
        let point = body_point(&model, digit, &angles, s, local);
        load.add_point_force(
            &digit_kinematics(d, &angles),
            &segments(&model, digit),
            (s, None),
            point,
            force,
            0.0,
        );
        for j in 0..d.dofs.len() {
            // τⱼ = f·∂p/∂aⱼ, by central differences of the forward kinematics.
            let h = 1e-6;
            let (mut up, mut down) = (angles, angles);
            up[j] += h;
            down[j] -= h;
            let dp = (body_point(&model, digit, &up, s, local)
                - body_point(&model, digit, &down, s, local))
                / (2.0 * h);
            let expected = force.dot(dp);
            assert!(
                (load.torque[j] - expected).abs() < 1e-8,
                "segment {s} DOF {j}: {} against {expected} N·m",
                load.torque[j]
            );
        }
    }
}

#[test]
fn a_contact_between_two_phalanxes_of_one_digit_turns_only_the_joints_between() {
    let model = HandModel::generic();
    let digit = Digit::Middle;
    let d = model.digit(digit);
    let angles = [0.5, 0.0, 1.2, 0.4];
    let point = body_point(&model, digit, &angles, 1, DVec3::new(0.002, -0.007, 0.0));
    let mut load = DigitLoad::default();
    // The middle phalanx's pulp pushed by the proximal one's in the flexion crease.
    load.add_point_force(
        &digit_kinematics(d, &angles),
        &segments(&model, digit),
        (1, Some(0)),
        point,
        DVec3::new(0.5, 0.8, 0.0),
        100.0,
    );
    for (j, dof) in d.dofs.iter().enumerate() {
        let between = dof.segment == 1;
        assert_eq!(
            load.torque[j] != 0.0,
            between,
            "{:?}: {} N·m",
            dof.kind,
            load.torque[j]
        );
    }
}

/// The fingertip pushed on by a linear spring along −Y from the plane `y = plane` (N/m):
/// the contact law the coupling test closes the loop with.
fn plane_force(tip: DVec3, plane: f64, k: f64) -> DVec3 {
    DVec3::Y * (k * (plane - tip.y)).max(0.0)
}

#[test]
fn the_staggered_coupling_converges_to_the_exact_balance() {
    // Index FDP flexes the finger into a stiff plane below its tip. Each "step" solves the
    // equilibrium with the load measured at the last angles, as the simulation does; the
    // fixed point must be a true equilibrium of tendons, joint stiffness and contact, reached
    // geometrically.
    let model = HandModel::generic();
    let digit = Digit::Index;
    let d = model.digit(digit);
    let mut forces = ForceTable::default();
    forces[digit.index()][TendonKind::Fdp.index()] = 4.0;
    let options = SolverOptions::default();
    let free = solve_loaded_hand(&model, &forces, &[], &AngleTable::default(), &options);
    let free_tip = digit_kinematics(d, &digit_angles(d, &free.angles)).tip;
    let rest_tip = digit_kinematics(d, &[0.0; MAX_DOFS]).tip;
    // Halfway between the open tip and where the tendon alone would take it.
    let plane = 0.5 * (free_tip.y + rest_tip.y);
    let k = 2000.0;
    let mut angles = AngleTable::default();
    let mut loads = vec![DigitLoad::default(); model.digits.len()];
    let mut residuals = Vec::new();
    for _ in 0..60 {
        let sol = solve_loaded_hand(&model, &forces, &loads, &angles, &options);
        assert!(
            sol.converged,
            "step {}: KKT residual {} N·m after {} iterations",
            residuals.len(),
            sol.kkt_residual,
            sol.iterations
        );
        angles = sol.angles;
        let a = digit_angles(d, &angles);
        let kin = digit_kinematics(d, &a);
        let f = plane_force(kin.tip, plane, k);
        let mut load = DigitLoad {
            at: a,
            ..Default::default()
        };
        let last = d.phalanges.len() - 1;
        // The tangent stiffness of the plane, as the simulation's secant estimate would give
        // for a linear law (times its safety factor of 2).
        load.add_point_force(
            &kin,
            &segments(&model, digit),
            (last, None),
            kin.tip,
            f,
            2.0 * k,
        );
        let balanced = digit_angles(d, &sol.contact_torque);
        residuals.push(
            load.torque
                .iter()
                .zip(balanced)
                .map(|(m, b)| (m - b).abs())
                .fold(0.0, f64::max),
        );
        loads[digit.index()] = load;
    }
    // Stationarity of the full energy at the fixed point: k(a − rest) − τ_tendon − Jᵀf = 0
    // on free DOFs.
    let a = digit_angles(d, &angles);
    let kin = digit_kinematics(d, &a);
    let f = plane_force(kin.tip, plane, k);
    assert!(f.y > 0.1, "the plane holds the finger: {f} N");
    let final_sol = solve_loaded_hand(&model, &forces, &loads, &angles, &options);
    for (j, dof) in d.dofs.iter().enumerate() {
        let row = digit.index();
        let kind = dof.kind.index();
        let angle = a[j];
        if angle <= dof.limits.min || angle >= dof.limits.max {
            continue;
        }
        let contact = (kin.tip - kin.pivots[j]).cross(f).dot(kin.axes[j]);
        let imbalance =
            dof.stiffness * (angle - dof.rest_angle) - final_sol.drive_torque[row][kind] - contact;
        assert!(
            imbalance.abs() < 1e-6,
            "{:?}: imbalance {imbalance} N·m",
            dof.kind
        );
    }
    assert!(
        (kin.tip.y - plane).abs() < 2e-3,
        "the tip rests on the plane: {} against {plane} m",
        kin.tip.y
    );
    println!(
        "coupling residuals (N·m): {:?}",
        residuals
            .iter()
            .map(|r| format!("{r:.1e}"))
            .collect::<Vec<_>>()
    );
    assert!(residuals[59] < 1e-9, "converged: {:e} N·m", residuals[59]);
    assert!(
        residuals[20] < 1e-3 * residuals[1].max(1e-12),
        "geometric: {:e} after 20 steps from {:e}",
        residuals[20],
        residuals[1]
    );
}

#[test]
fn a_barrier_stops_the_finger_and_its_push_is_the_contact_torque() {
    // Index FDP into a plane barrier under the middle of its distal phalanx, no tissue: the
    // bone stops within the barrier's give, and the force the barrier reports on the object
    // is, through Jᵀ, the contact torque the equilibrium balanced (Newton's third law).
    let model = HandModel::generic();
    let digit = Digit::Index;
    let d = model.digit(digit);
    let mut forces = ForceTable::default();
    forces[digit.index()][TendonKind::Fdp.index()] = 6.0;
    let options = SolverOptions::default();
    let segs = segments(&model, digit);
    let at = [0.3, 0.0, 0.4, 0.3];
    let kin = digit_kinematics(d, &at);
    let last = d.phalanges.len() - 1;
    let point = kin.bones[1 + last].transform_point(DVec3::X * (0.5 * d.phalanges[last].length));
    let normal = DVec3::Y;
    let mut load = DigitLoad {
        at,
        ..Default::default()
    };
    load.add_barrier(
        &kin,
        &segs,
        (last, 0, 0),
        point,
        (point - normal * 0.0055, normal),
        0.002,
    );
    let mut loads = vec![DigitLoad::default(); model.digits.len()];
    loads[digit.index()] = load;
    let mut warm = AngleTable::default();
    for (j, dof) in d.dofs.iter().enumerate() {
        warm[digit.index()][dof.kind.index()] = at[j];
    }
    let free = solve_loaded_hand(&model, &forces, &[], &warm, &options);
    let sol = solve_loaded_hand(&model, &forces, &loads, &warm, &options);
    assert!(sol.converged, "KKT residual {} N·m", sol.kkt_residual);
    let a = digit_angles(d, &sol.angles);
    let push = load.barrier_forces(&a).next().unwrap();
    let (object, on_object) = (push.object, push.force);
    assert_eq!(object, 0);
    assert!(
        on_object.y < -0.5,
        "the bone pushes the object: {on_object} N"
    );
    let a_free = digit_angles(d, &free.angles);
    assert!(a[0] < a_free[0], "the barrier holds the MCP back");
    let contact = digit_angles(d, &sol.contact_torque);
    for (j, &s) in segs.iter().enumerate() {
        let expected = if s <= last {
            (point - kin.pivots[j]).cross(-on_object).dot(kin.axes[j])
        } else {
            0.0
        };
        // The barrier is linear in the angles about `at`, so the push acts through the
        // point's linearised motion: compare to first order in the step.
        assert!(
            (contact[j] - expected).abs() < 0.05 * expected.abs() + 1e-9,
            "DOF {j}: contact torque {} against Jᵀf {expected} N·m",
            contact[j]
        );
    }
}

fn flexors(fdp: f64, fds: f64) -> ForceTable {
    let mut forces = ForceTable::default();
    for digit in [Digit::Index, Digit::Middle, Digit::Ring, Digit::Little] {
        forces[digit.index()][TendonKind::Ext.index()] = 0.5;
        forces[digit.index()][TendonKind::Fdp.index()] = fdp;
        forces[digit.index()][TendonKind::Fds.index()] = fds;
    }
    // The grasp scenarios' thumb: CMC held at 0, MCP and IP 0.16 rad (the inverse's forces;
    // FPL 1 N alone flexes the CMC 3° into the index, which then never rests).
    let thumb = &mut forces[Digit::Thumb.index()];
    thumb[TendonKind::Fpl.index()] = 1.1242;
    thumb[TendonKind::Epl.index()] = 0.5116;
    thumb[TendonKind::Epb.index()] = 0.3747;
    thumb[TendonKind::Apl.index()] = 0.1434;
    forces
}

/// A hand with tissue and a fixed 60 mm ball in its palm (the power-grasp scenario's), the
/// fingers closing on it over 0.4 s and held to 1.5 s: the deepest tissue dent (m), the
/// largest penetration (m) and volume error, the final angles and the simulation.
fn grasp(reaction: bool) -> (f64, f64, f64, HandSimulation) {
    grasp_object(fixed_ball(), reaction)
}

/// `assets/scenarios/objects/wrap_cylinder.ron`'s fixed cylinder: 30 mm across, 70 mm long,
/// across the palm under the proximal phalanxes (its axis, local Y, turned onto the hand's Z).
fn wrap_cylinder() -> ContactObject {
    ContactObject::new(
        SharedShape::cylinder(0.035, 0.015),
        BonePose {
            rotation: DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2),
            translation: DVec3::new(0.105, -0.045, 0.01),
        },
    )
    .unwrap()
}

/// The power grasp scenario's fixed 60 mm ball in the palm.
fn fixed_ball() -> ContactObject {
    ContactObject::new(
        SharedShape::ball(0.03),
        BonePose {
            rotation: DQuat::IDENTITY,
            translation: DVec3::new(0.08, -0.055, 0.005),
        },
    )
    .unwrap()
}

/// [`grasp`] of any fixed object.
fn grasp_object(object: ContactObject, reaction: bool) -> (f64, f64, f64, HandSimulation) {
    let mut sim = HandSimulation::new(HandModel::generic(), None);
    sim.options.reaction = reaction;
    sim.set_tissue(Some(&TissueConfig::default())).unwrap();
    sim.tissue.as_mut().unwrap().add_object(object);
    sim.drive.retarget(&flexors(3.0, 2.0), 0.4).unwrap();
    let options = TissueStepOptions::default();
    let (mut dent, mut pen, mut vol): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for _ in 0..150 {
        let (solution, stats) = sim.step(0.01, &options);
        assert!(
            solution.converged,
            "KKT residual {} N·m",
            solution.kkt_residual
        );
        dent = dent.max(sim.tissue.as_ref().unwrap().deepest_dent());
        pen = pen.max(stats.max_penetration_after);
        vol = vol.max(stats.max_volume_error);
    }
    (dent, pen, vol, sim)
}

#[test]
fn a_held_power_grasp_settles_instead_of_cycling() {
    // Taken as measured, the coupling cycled: the ring's pulp, one to three nodes on the palm
    // pad, was measured 50× stiffer one step than the next, and the finger swung 6.2° a step
    // for the whole hold (the relaxation's module doc). Relaxed, the hold settles.
    assert!(
        HandSimulation::new(HandModel::generic(), None)
            .options
            .reaction,
        "the reaction is on by default"
    );
    let (_, _, _, mut sim) = grasp(true);
    let options = TissueStepOptions::default();
    let mut largest_turn: f64 = 0.0;
    let mut residual: f64 = 0.0;
    for _ in 0..30 {
        let before = sim.angles;
        sim.step(0.01, &options);
        for (new, old) in sim.angles.iter().zip(&before) {
            for (a, b) in new.iter().zip(old) {
                largest_turn = largest_turn.max((a - b).abs());
            }
        }
        residual = residual.max(sim.report.reaction_residual);
    }
    println!(
        "held grasp, 1.5 to 1.8 s: largest joint turn {:.4}° a step, largest coupling \
         residual {residual:.2e} N·m",
        largest_turn.to_degrees()
    );
    assert!(
        largest_turn.to_degrees() < 0.25,
        "a joint still turns {:.3}° a step",
        largest_turn.to_degrees()
    );
    assert!(residual < 2e-3, "coupling residual {residual} N·m");
}

#[test]
fn held_grasps_come_to_rest_within_the_wake_angle_of_their_balance() {
    // A pulp whose contact set gains and loses a node keeps its digit cycling by 1e-4 to 2e-3
    // rad a step: never below the still angle, so the held power grasp never rested (0 of 50
    // steps free, 249 µs a step). Held still, a loaded digit that stays in a small box rests.
    let ball = fixed_ball();
    let cylinder = wrap_cylinder();
    for (name, object) in [("ball", ball), ("cylinder", cylinder)] {
        let (_, _, _, mut sim) = grasp_object(object, true);
        let options = TissueStepOptions::default();
        let mut rested = 0;
        for _ in 0..30 {
            sim.step(0.01, &options);
            rested += sim.tissue.as_ref().unwrap().last_step_rested() as usize;
        }
        // Where a fresh solve would put the digits against the loads they rest on.
        let fresh = solve_loaded_hand(
            &sim.model,
            sim.drive.current(),
            &sim.loads,
            &sim.angles,
            &sim.options.solver,
        );
        let lag = fresh
            .angles
            .iter()
            .flatten()
            .zip(sim.angles.iter().flatten())
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        println!(
            "held {name}: {rested} of 30 steps at rest, digits {:.3}° from a fresh solve",
            lag.to_degrees()
        );
        assert!(rested >= 25, "{name}: {rested} of 30 at rest");
        assert!(lag <= WAKE_ANGLE, "{name}: {lag} rad from the balance");
    }
}

#[test]
fn a_power_grasp_of_a_fixed_ball_stops_short_of_the_limits_with_the_tissue_whole() {
    let (dent, pen, vol, sim) = grasp(true);
    let (dent_off, _, vol_off, _) = grasp(false);
    println!(
        "with the reaction: dent {:.2} mm, penetration {:.4} mm, volume error {vol:.1e}; \
         without: dent {:.2} mm, volume error {vol_off:.1e}",
        dent * 1e3,
        pen * 1e3,
        dent_off * 1e3
    );
    let model = &sim.model;
    let ball = DVec3::new(0.08, -0.055, 0.005);
    let mut touching = 0;
    for digit in [Digit::Index, Digit::Middle, Digit::Ring, Digit::Little] {
        let d = model.digit(digit);
        let a = digit_angles(d, &sim.angles);
        let mcp = a[d
            .dofs
            .iter()
            .position(|x| x.kind == DofKind::McpFlexion)
            .unwrap()];
        let limit = d
            .dofs
            .iter()
            .find(|x| x.kind == DofKind::McpFlexion)
            .unwrap()
            .limits
            .max;
        assert!(
            mcp < limit - 0.2,
            "{digit:?} MCP {:.0}° stops short of its limit {:.0}°",
            mcp.to_degrees(),
            limit.to_degrees()
        );
        // No bone axis inside the ball by more than the clearance it keeps, with 1 mm slack.
        let kin = digit_kinematics(d, &a);
        for (s, ph) in d.phalanges.iter().enumerate() {
            for f in [0.25, 0.5, 0.75, 1.0] {
                let p = kin.bones[1 + s].transform_point(DVec3::X * (f * ph.length));
                let gap = p.distance(ball) - 0.03 - ph.radius;
                assert!(
                    gap > BONE_CLEARANCE - 1e-3,
                    "{digit:?} phalanx {s}: bone {:.2} mm off the ball",
                    gap * 1e3
                );
                if gap < BONE_CLEARANCE + 1e-3 {
                    touching += 1;
                }
            }
        }
    }
    assert!(touching > 0, "the fingers close on the ball");
    let ball_load = &sim.tissue.as_ref().unwrap().object_loads()[0];
    println!(
        "grasp: the hand pushes the ball with {:.3} N ({:.3} N·m about its centre), {} pulp \
         nodes holding force; reaction residual {:.1e} N·m",
        ball_load.force.length(),
        ball_load.torque.length(),
        ball_load.contacts,
        sim.report.reaction_residual
    );
    assert!(
        ball_load.force.length() > 0.1,
        "the grasp force is reported"
    );
    assert!(pen <= 0.05e-3, "penetration {} mm", pen * 1e3);
    assert!(vol <= 1e-3, "volume error {vol}");
    assert!(
        dent < 0.5 * dent_off,
        "the reaction keeps the pulps whole: {:.1} mm against {:.1} mm without",
        dent * 1e3,
        dent_off * 1e3
    );
    assert!(sim.report.reaction_residual.is_finite());
    // Without the reaction the bones drive into the ball and crush the pulps (their volume
    // is restored around the bone, 1.0e-4, but they are dented by centimetres).
    assert!(
        dent_off > 0.02,
        "dent {:.1} mm without the reaction (volume error {vol_off:.1e})",
        dent_off * 1e3
    );
}

#[test]
fn a_wrap_of_a_fixed_30_mm_cylinder_keeps_the_tissue_within_its_bounds() {
    let cylinder = wrap_cylinder();
    let (dent, pen, vol, sim) = grasp_object(cylinder, true);
    let load = &sim.tissue.as_ref().unwrap().object_loads()[0];
    println!(
        "wrap: dent {:.2} mm, penetration {:.4} mm, volume error {vol:.1e}, {:.3} N on the \
         cylinder",
        dent * 1e3,
        pen * 1e3,
        load.force.length()
    );
    assert!(pen <= 0.05e-3, "penetration {} mm", pen * 1e3);
    // It was 4.9e-3 while the volume restored after the push off the objects moved the
    // nodes just put on the cylinder back into it.
    assert!(vol <= 1e-3, "volume error {vol}");
    assert!(load.force.length() > 0.1, "the wrap force is reported");
    for digit in [Digit::Index, Digit::Middle, Digit::Ring, Digit::Little] {
        let d = sim.model.digit(digit);
        let a = digit_angles(d, &sim.angles);
        let k = d
            .dofs
            .iter()
            .position(|x| x.kind == DofKind::McpFlexion)
            .unwrap();
        assert!(
            a[k] < d.dofs[k].limits.max - 0.2,
            "{digit:?} MCP {:.0}° stops on the cylinder, short of its limit",
            a[k].to_degrees()
        );
    }
}

/// The radius of `index_over_a_ball`'s ball (m).
const BALL_RADIUS: f64 = 0.01;

/// A hand with tissue on the index alone, its reaction on, and a 20 mm ball 3 mm palmar of
/// where the bones' clearance ends under the middle of the index's proximal phalanx: the
/// simulation, the ball's object index and its centre (m, hand frame).
fn index_over_a_ball() -> (HandSimulation, usize, DVec3) {
    let mut sim = HandSimulation::new(HandModel::generic(), None);
    sim.options.reaction = true;
    let config = TissueConfig {
        digits: [false, true, false, false, false],
        palm: false,
        ..Default::default()
    };
    sim.set_tissue(Some(&config)).unwrap();
    let d = sim.model.digit(Digit::Index);
    let proximal = &d.phalanges[0];
    let kinematics = digit_kinematics(d, &digit_angles(d, &sim.angles));
    let middle = kinematics.bones[1].transform_point(DVec3::X * (0.5 * proximal.length));
    let start = middle - DVec3::Y * (proximal.radius + BONE_CLEARANCE + BALL_RADIUS + 3e-3);
    let at = BonePose {
        rotation: DQuat::IDENTITY,
        translation: start,
    };
    let ball = ContactObject::new(SharedShape::ball(BALL_RADIUS as f32), at).unwrap();
    let k = sim.tissue.as_mut().unwrap().add_object(ball);
    (sim, k, start)
}

#[test]
fn a_moving_object_stops_the_bone_where_it_is_now_not_where_it_was() {
    // A 20 mm ball rises into the index's proximal phalanx from the palmar side at 0.1 m/s
    // (1 mm a step, 8 mm in all: the MCP is pushed back about 14°, short of its −30° limit).
    // The bones' barriers take the ball where it is at the end of the step, so no axis sample
    // comes nearer than the clearance by more than the barrier's give (a step behind, it
    // would come 1 mm nearer).
    let (mut sim, k, start) = index_over_a_ball();
    let d = sim.model.digit(Digit::Index).clone();
    let axis_point = |sim: &HandSimulation, s: usize, f: f64| {
        let a = digit_angles(&d, &sim.angles);
        digit_kinematics(&d, &a).bones[1 + s]
            .transform_point(DVec3::X * (f * d.phalanges[s].length))
    };
    let radius = BALL_RADIUS;
    let at = |y: f64| BonePose {
        rotation: DQuat::IDENTITY,
        translation: start + DVec3::Y * y,
    };
    let options = TissueStepOptions::default();
    let mut closest = f64::INFINITY;
    for step in 1..=8 {
        let centre = at(1e-3 * step as f64);
        sim.tissue.as_mut().unwrap().move_object(k, centre).unwrap();
        sim.step(0.01, &options);
        for (s, phalanx) in d.phalanges.iter().enumerate() {
            for f in [0.25, 0.5, 0.75, 1.0] {
                let gap =
                    axis_point(&sim, s, f).distance(centre.translation) - radius - phalanx.radius;
                closest = closest.min(gap);
            }
        }
    }
    let mcp = digit_angles(&d, &sim.angles)[0];
    println!(
        "ball rising into the index: closest bone {:.3} mm from the ball (clearance {:.1} mm), \
         MCP {:.1}°",
        closest * 1e3,
        BONE_CLEARANCE * 1e3,
        mcp.to_degrees()
    );
    assert!(
        mcp < -0.05,
        "the ball pushes the finger back: MCP {mcp} rad"
    );
    assert!(
        closest > BONE_CLEARANCE - 0.4e-3,
        "the bone came {:.3} mm from the ball",
        closest * 1e3
    );
}

#[test]
fn a_ball_slid_along_the_bone_that_presses_it_is_held_back_by_friction_within_the_cone() {
    // The ball of the test above, risen 8 mm into the index's proximal phalanx (its barrier
    // pushing; the finger turning back under it leaves the stick stretched distally), then
    // slid distally along the phalanx, 0.1 mm a step: the stick's friction on the ball falls
    // step by step, turns against the slide, never passes the static cone μₛN, and once the
    // stick has given slides at the kinetic μₖN (`collision::bone_friction`).
    let (mut sim, k, start) = index_over_a_ball();
    let at = |x: f64, y: f64| BonePose {
        rotation: DQuat::IDENTITY,
        translation: start + DVec3::new(x, y, 0.0),
    };
    let friction = sim.tissue.as_ref().unwrap().objects()[k].friction;
    let options = TissueStepOptions::default();
    // The finger presses back: 1 N of FDP.
    let mut forces = ForceTable::default();
    forces[Digit::Index.index()][TendonKind::Fdp.index()] = 1.0;
    sim.drive.retarget(&forces, 0.0).unwrap();
    for step in 1..=8 {
        let pose = at(0.0, 1e-3 * step as f64);
        sim.tissue.as_mut().unwrap().move_object(k, pose).unwrap();
        sim.step(0.01, &options);
    }
    let mut along = Vec::new();
    let mut largest_ratio = 0.0_f64;
    for step in 1..=30 {
        let pose = at(1e-4 * step as f64, 8e-3);
        sim.tissue.as_mut().unwrap().move_object(k, pose).unwrap();
        sim.step(0.01, &options);
        let object = &sim.tissue.as_ref().unwrap().object_loads()[k];
        let (f, push) = (object.bone_friction, object.bone_push);
        assert!(
            push > 0.0,
            "step {step}: the bone presses the ball ({push} N)"
        );
        along.push(f.x);
        largest_ratio = largest_ratio.max(f.length() / push);
    }
    let object = &sim.tissue.as_ref().unwrap().object_loads()[k];
    let sliding = object.bone_friction.length() / object.bone_push;
    println!(
        "ball slid 3 mm along the pressing phalanx: the bones' friction along the slide {} N; at most {largest_ratio:.3} of their push (μs {}), at the end {sliding:.3} (μk {})",
        along
            .iter()
            .step_by(3)
            .map(|x| format!("{x:.3}"))
            .collect::<Vec<_>>()
            .join(" "),
        friction.static_coefficient,
        friction.dynamic_coefficient
    );
    assert!(
        along[..6].windows(2).all(|w| w[1] < w[0]),
        "sticking, the slide stretches the stick against it: {:?}",
        &along[..6]
    );
    assert!(
        along[20..].iter().all(|&x| x < -0.1),
        "sliding, the friction opposes the slide: {:?}",
        &along[20..]
    );
    assert!(
        largest_ratio <= friction.static_coefficient + 1e-9,
        "friction {largest_ratio} of the push, past μs {}",
        friction.static_coefficient
    );
    assert!(
        (sliding - friction.dynamic_coefficient).abs() < 0.05 * friction.dynamic_coefficient,
        "sliding at {sliding} of the push, not μk {}",
        friction.dynamic_coefficient
    );
}
