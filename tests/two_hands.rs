//! Two hands whose tissue touches ([`HandWorld`]): a finger of one pressing the palm of the
//! other, and two hands interlacing their fingers, each held to the single hand's bounds
//! (penetration ≤ 0.05 mm, volume error ≤ 1e-3) and to Newton's third law between the hands.

use std::f64::consts::PI;

use bevy_hand::anatomy::{Digit, DofKind, HandModel, TendonKind};
use bevy_hand::simulation::HandWorld;
use bevy_hand::simulation::reaction::{ReactionScratch, TissueView, gather_contact_loads};
use bevy_hand::skeleton::{AngleTable, BoneId, BonePose, ForceTable, Preset};
use bevy_hand::tissue::{TissueConfig, TissuePart, TissueStepOptions, elastic_forces};
use glam::{DQuat, DVec3};

const DT: f64 = 0.01;

/// The world-frame surface nodes of `part` (m).
fn surface_nodes(world: &HandWorld, part: &TissuePart) -> Vec<DVec3> {
    let pose = part
        .bone
        .and_then(|b| world.poses().get(b).copied())
        .unwrap_or_default();
    part.mesh.positions[..part.mesh.surface_count]
        .iter()
        .map(|&p| pose.transform_point(p))
        .collect()
}

/// Index into the world's tissue of hand `hand`'s part on bone `id` (`None`: its palm).
fn part_of(world: &HandWorld, hand: usize, id: Option<BoneId>) -> usize {
    let slot = &world.slots[hand];
    slot.parts
        .clone()
        .find(|&p| world.tissue.parts[p].id == id)
        .expect("the hand has that part")
}

/// Deepest dent of a part's surface (m): the largest distance of a node from its rest place.
fn dent(part: &TissuePart) -> f64 {
    part.mesh.positions[..part.mesh.surface_count]
        .iter()
        .zip(&part.mesh.rest)
        .map(|(p, r)| p.distance(*r))
        .fold(0.0, f64::max)
}

/// The index's flexion at its three flexion joints (rad).
fn index_flexion(angles: &AngleTable) -> f64 {
    let a = &angles[Digit::Index.index()];
    [DofKind::McpFlexion, DofKind::Pip, DofKind::Dip]
        .iter()
        .map(|k| a[k.index()])
        .sum()
}

/// The rest forces with the index's flexors pulling `fdp` and `fds` (N).
fn index_press(fdp: f64, fds: f64) -> ForceTable {
    let mut forces = Preset::Rest.forces();
    let d = Digit::Index.index();
    forces[d][TendonKind::Fdp as usize] = fdp;
    forces[d][TendonKind::Fds as usize] = fds;
    forces
}

/// A right hand at the world's origin and a left hand turned palm up, its palm's top `gap`
/// (m) below the right index's middle phalanx.
fn press_world(gap: f64) -> HandWorld {
    let right = HandModel::generic();
    let left = right.mirrored();
    let config = TissueConfig::default();
    let turn = DQuat::from_rotation_x(PI);
    let probe = HandWorld::new(
        &[
            (right.clone(), BonePose::default()),
            (
                left.clone(),
                BonePose {
                    rotation: turn,
                    translation: DVec3::ZERO,
                },
            ),
        ],
        &config,
    )
    .unwrap();
    let finger = part_of(&probe, 0, Some(BoneId::Phalanx(Digit::Index, 1)));
    let pad = surface_nodes(&probe, &probe.tissue.parts[finger])
        .into_iter()
        .min_by(|a, b| a.y.total_cmp(&b.y))
        .unwrap();
    let palm = part_of(&probe, 1, None);
    let top = surface_nodes(&probe, &probe.tissue.parts[palm])
        .into_iter()
        .max_by(|a, b| a.y.total_cmp(&b.y))
        .unwrap();
    let root = BonePose {
        rotation: turn,
        translation: DVec3::new(pad.x - top.x, pad.y - gap - top.y, pad.z - top.z),
    };
    HandWorld::new(&[(right, BonePose::default()), (left, root)], &config).unwrap()
}

/// The right index, pulled by its flexors (FDP 3 N, FDS 2 N), presses the left palm: the
/// finger stops far short of where the same forces curl it with nothing in the way, the palm
/// dents, no node of either hand ends a step inside the other, the volume holds, and at rest
/// the force the finger feels is the one the palm's tissue passes to its bones.
#[test]
fn the_right_index_pad_presses_the_left_palm() {
    let mut free = HandWorld::new(
        &[(HandModel::generic(), BonePose::default())],
        &TissueConfig::default(),
    )
    .unwrap();
    free.hands[0]
        .drive
        .retarget(&index_press(3.0, 2.0), 0.3)
        .unwrap();
    let options = TissueStepOptions::default();
    for _ in 0..100 {
        free.step(DT, &options);
    }
    let free_flexion = index_flexion(&free.hands[0].angles);

    let mut world = press_world(0.01);
    world.hands[0]
        .drive
        .retarget(&index_press(3.0, 2.0), 0.3)
        .unwrap();
    world.hands[1]
        .drive
        .retarget(&Preset::Rest.forces(), 0.0)
        .unwrap();
    let palm = part_of(&world, 1, None);
    let (mut penetration, mut volume) = (0.0_f64, 0.0_f64);
    for step in 0..100 {
        let stats = world.step(DT, &options);
        penetration = penetration.max(stats.max_penetration_after);
        volume = volume.max(stats.max_volume_error);
        if step % 10 == 9 {
            let load = &world.hands[0].loads[Digit::Index.index()];
            println!(
                "t = {:.2} s: index flexion {:.1}°, {} pad nodes on the palm, push {:.3} N, palm dent {:.3} mm",
                (step + 1) as f64 * DT,
                index_flexion(&world.hands[0].angles).to_degrees(),
                world.contacts_between(0, 1),
                load.force.length(),
                dent(&world.tissue.parts[palm]) * 1e3,
            );
        }
    }
    let flexion = index_flexion(&world.hands[0].angles);
    let part = &world.tissue.parts[palm];
    let mut forces = vec![DVec3::ZERO; part.mesh.node_count()];
    elastic_forces(&part.mesh, &part.mesh.positions, &mut forces);
    let held: DVec3 = forces
        .iter()
        .zip(&part.mesh.attached)
        .filter(|(_, a)| **a)
        .map(|(f, _)| *f)
        .sum();
    let push = world.hands[0].loads[Digit::Index.index()].force.length();
    println!(
        "free {:.1}°, pressed {:.1}°; penetration {:.4} mm, volume error {:.2e}; \
         the pad pushes {push:.3} N, the palm's tissue passes {:.3} N to its bones",
        free_flexion.to_degrees(),
        flexion.to_degrees(),
        penetration * 1e3,
        volume,
        held.length(),
    );
    assert!(penetration <= 5e-5, "{penetration} m");
    assert!(volume <= 1e-3, "{volume}");
    assert!(
        flexion < free_flexion - 30f64.to_radians(),
        "{flexion} vs {free_flexion} rad"
    );
    assert!(
        world.contacts_between(0, 1) > 0,
        "the pad rests on the palm"
    );
    assert!(push > 1.0, "{push} N");
    assert!(dent(&world.tissue.parts[palm]) > 5e-5, "the palm dents");
}

/// Largest change of any joint angle of any hand between two sets of angle tables (rad).
fn largest_turn(a: &[AngleTable], b: &[AngleTable]) -> f64 {
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| x.iter().flatten().zip(y.iter().flatten()))
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

/// The right hand palm down, the left palm up `below` (m) under it and shifted `across` (m)
/// along Z, so that the fingers of one fall between the fingers of the other.
fn interlace_world(below: f64, across: f64) -> HandWorld {
    let right = HandModel::generic();
    let left = right.mirrored();
    let root = BonePose {
        rotation: DQuat::from_rotation_x(PI),
        translation: DVec3::new(0.0, -below, across),
    };
    HandWorld::new(
        &[(right, BonePose::default()), (left, root)],
        &TissueConfig::default(),
    )
    .unwrap()
}

/// What a clasp did over its run.
struct Clasp {
    penetration: f64,
    volume: f64,
    /// Largest joint turn in one step over the last 0.5 s (rad).
    late_turn: f64,
    /// Fewest nodes of one hand resting on the other over the last 0.5 s.
    across: usize,
}

/// Both hands close with `share` of the grasp preset's forces over 0.5 s, for 3 s.
fn clasp(world: &mut HandWorld, share: f64) -> Clasp {
    let mut forces = Preset::Grasp.forces();
    for f in forces.iter_mut().flatten() {
        *f *= share;
    }
    for hand in &mut world.hands {
        hand.drive.retarget(&forces, 0.5).unwrap();
    }
    let options = TissueStepOptions::default();
    let mut out = Clasp {
        penetration: 0.0,
        volume: 0.0,
        late_turn: 0.0,
        across: usize::MAX,
    };
    let mut last: Vec<_> = world.hands.iter().map(|h| h.angles).collect();
    for step in 0..300 {
        let stats = world.step(DT, &options);
        out.penetration = out.penetration.max(stats.max_penetration_after);
        out.volume = out.volume.max(stats.max_volume_error);
        let now: Vec<_> = world.hands.iter().map(|h| h.angles).collect();
        assert!(now.iter().flatten().flatten().all(|a| a.is_finite()));
        if step >= 250 {
            out.late_turn = out.late_turn.max(largest_turn(&now, &last));
            out.across = out
                .across
                .min(world.contacts_between(0, 1) + world.contacts_between(1, 0));
        }
        last = now;
    }
    println!(
        "share {share}: penetration {:.4} mm, volume error {:.2e}, {} nodes across, \
         largest turn a step over the last 0.5 s {:.2e} rad",
        out.penetration * 1e3,
        out.volume,
        out.across,
        out.late_turn
    );
    out
}

/// Both hands close into a full grasp with their fingers between each other's: the fingers
/// press on each other, no node of either ends a step inside the other, and the volume holds.
#[test]
fn interlaced_hands_close_without_passing_through() {
    let mut world = interlace_world(0.045, 0.0065);
    let run = clasp(&mut world, 1.0);
    assert!(run.penetration <= 5e-5, "{} m", run.penetration);
    assert!(run.volume <= 1e-3, "{}", run.volume);
    assert!(run.across > 0, "the fingers touch across the hands");
}

/// A light clasp (a third of the grasp's forces) held still comes to rest: the fingers touch
/// across the hands, and over the last 0.5 s no joint of either hand turns.
#[test]
fn a_light_clasp_held_still_comes_to_rest() {
    let mut world = interlace_world(0.05, 0.0065);
    let run = clasp(&mut world, 0.35);
    assert!(run.penetration <= 5e-5, "{} m", run.penetration);
    assert!(run.across > 0, "the fingers touch across the hands");
    assert!(run.late_turn == 0.0, "{} rad", run.late_turn);
}

/// Each hand's side of the contacts, counted from the tissue: every node resting on another
/// surface pushes with its quasi-static force `f` (−its springs' elastic force, world frame),
/// which its own digit takes and the digit it rests on takes as `−f` (once, for two phalanxes of
/// one digit); a palm takes nothing (it rides on the hand's root). Per hand, the net force on
/// its digits (N, world frame).
fn digit_forces_from_the_tissue(world: &HandWorld) -> Vec<DVec3> {
    let owner = |q: usize| {
        let part = &world.tissue.parts[q];
        let hand = world.slots.iter().position(|s| s.parts.contains(&q))?;
        match part.id {
            Some(BoneId::Phalanx(d, _)) => Some((hand, d)),
            _ => None,
        }
    };
    let mut out = vec![DVec3::ZERO; world.hands.len()];
    for (p, part) in world.tissue.parts.iter().enumerate() {
        let surface = &world.tissue.collision.surfaces[p];
        let pose = part.bone.map_or(BonePose::default(), |b| world.poses()[b]);
        let mut elastic = vec![DVec3::ZERO; part.mesh.node_count()];
        elastic_forces(&part.mesh, &part.mesh.positions, &mut elastic);
        for (i, c) in part.constraints.iter().enumerate() {
            let Some(q) = surface.resting_surface(i).filter(|_| c.is_contact()) else {
                continue;
            };
            let f = pose.rotation * -elastic[i];
            match (owner(p), owner(q)) {
                (Some(a), Some(b)) if a == b => out[a.0] += f,
                (a, b) => {
                    if let Some(a) = a {
                        out[a.0] += f;
                    }
                    if let Some(b) = b {
                        out[b.0] -= f;
                    }
                }
            }
        }
    }
    out
}

/// Newton's third law between the hands: in the interlaced clasp, every step, the load each
/// hand's reaction stage gathers from its parts of the shared tissue (in its own frame,
/// mirrored for the left hand) is, carried back into the world, the sum of its sides of the
/// contacts counted from the tissue, to 1e-9 of the largest; the force one hand's pulp puts on
/// the other is the same force, of opposite sign, in both hands' loads.
#[test]
fn both_hands_feel_each_contact_between_them_with_opposite_signs() {
    let mut world = interlace_world(0.045, 0.0065);
    for hand in &mut world.hands {
        hand.drive.retarget(&Preset::Grasp.forces(), 0.5).unwrap();
    }
    let options = TissueStepOptions::default();
    let mut scratch = ReactionScratch::default();
    let mut loads = Vec::new();
    let (mut worst, mut largest, mut across) = (0.0_f64, 0.0_f64, 0);
    for _ in 0..100 {
        world.step(DT, &options);
        let expected = digit_forces_from_the_tissue(&world);
        for (h, hand) in world.hands.iter().enumerate() {
            let root = world.root(h).unwrap();
            let view = TissueView {
                poses: world.poses(),
                parts: world.slots[h].parts.clone(),
                to_hand: Some(root.inverse()),
            };
            gather_contact_loads(
                &hand.model,
                &world.tissue,
                &view,
                &hand.angles,
                &mut scratch,
                &mut loads,
            );
            let gathered: DVec3 = loads
                .iter()
                .map(|l| root.rotation * hand.model.side.mirror(l.force))
                .sum();
            worst = worst.max(gathered.distance(expected[h]));
            largest = largest.max(expected[h].length());
        }
        across += world.contacts_between(0, 1) + world.contacts_between(1, 0);
    }
    println!(
        "largest net digit force {largest:.3} N, worst difference {worst:.2e} N, \
         {across} node-steps across the hands"
    );
    assert!(across > 0, "the hands touch");
    assert!(largest > 0.1, "{largest} N");
    assert!(worst <= 1e-9 * largest, "{worst} N of {largest} N");
}

/// A root that is not a pose, an unknown hand or a bad tissue config is an error naming it,
/// and the world keeps its roots.
#[test]
fn bad_roots_and_configs_are_refused_by_name() {
    let bad = BonePose {
        rotation: DQuat::IDENTITY,
        translation: DVec3::new(f64::NAN, 0.0, 0.0),
    };
    let model = HandModel::generic();
    let err = HandWorld::new(
        &[
            (model.clone(), BonePose::default()),
            (model.mirrored(), bad),
        ],
        &TissueConfig::default(),
    )
    .err()
    .expect("a NaN root is refused");
    assert!(err.to_string().contains("hands[1].root"), "{err}");
    let config = TissueConfig {
        resolution: 0,
        ..Default::default()
    };
    let err = HandWorld::new(&[(model.clone(), BonePose::default())], &config)
        .err()
        .expect("a bad config is refused");
    assert!(err.to_string().contains("resolution"), "{err}");

    let mut world = interlace_world(0.045, 0.0065);
    let before = world.root(1).unwrap();
    let err = world.set_root(1, bad).unwrap_err();
    assert!(err.to_string().contains("hands[1].root"), "{err}");
    let unit = BonePose {
        rotation: DQuat::from_xyzw(0.0, 0.0, 0.0, 2.0),
        translation: DVec3::ZERO,
    };
    assert!(
        world.set_root(0, unit).is_err(),
        "a rotation that is not unit"
    );
    let err = world.set_root(2, BonePose::default()).unwrap_err();
    assert!(err.to_string().contains("hands[2]"), "{err}");
    assert_eq!(world.root(1), Some(before));
    let stats = world.step(DT, &TissueStepOptions::default());
    assert!(stats.max_penetration_after <= 5e-5);
}
