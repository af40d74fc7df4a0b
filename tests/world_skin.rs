//! The skins of the hands of a `HandWorld`: each is placed in its hand's frame over its bones and
//! its part of the shared tissue. A hand that touches nothing (not even itself), wherever its
//! root puts it, has the skin the same hand has stepped alone; in a clasp each skin stays over its own hand's
//! tissue as the fingers press on each other; a bad skin config or hand is refused by name.

use std::f64::consts::PI;

use bevy_hand::anatomy::{Digit, HandModel, TendonKind};
use bevy_hand::simulation::{HandSimulation, HandWorld, WorldError};
use bevy_hand::skeleton::{BonePose, ForceTable, Preset};
use bevy_hand::skin::{SkinConfig, SkinSurface};
use bevy_hand::tissue::{TissueConfig, TissuePart, TissueStepOptions};
use glam::{DQuat, DVec3};

const DT: f64 = 0.01;

/// The largest distance between two skins' vertices (m).
fn skin_gap(a: &SkinSurface, b: &SkinSurface) -> f64 {
    a.positions
        .iter()
        .zip(&b.positions)
        .map(|(p, q)| glam::Vec3::from_array(*p).distance(glam::Vec3::from_array(*q)) as f64)
        .fold(0.0, f64::max)
}

/// Every finger's extensor pulling 1 N and the thumb's EPL 0.5 N: the digits open past flat,
/// and no pulp meets another.
fn opening() -> ForceTable {
    let mut f = ForceTable::default();
    for d in [Digit::Index, Digit::Middle, Digit::Ring, Digit::Little] {
        f[d.index()][TendonKind::Ext.index()] = 1.0;
    }
    f[Digit::Thumb.index()][TendonKind::Epl.index()] = 0.5;
    f
}

/// A lone hand of `model` with the default tissue and skin, opening.
fn lone(model: HandModel) -> HandSimulation {
    let mut sim = HandSimulation::new(model, Some(&TissueConfig::default()))
        .with_skin(&SkinConfig::default())
        .unwrap();
    sim.drive.retarget(&opening(), 0.3).unwrap();
    sim
}

#[test]
fn a_hand_touching_nothing_has_the_skin_it_has_alone() {
    // A right hand at the world's origin and a left hand turned palm up a metre away: they
    // never meet.
    let away = BonePose {
        rotation: DQuat::from_rotation_x(PI),
        translation: DVec3::new(0.0, -1.0, 0.3),
    };
    let right = HandModel::generic();
    let left = right.mirrored();
    let mut world = HandWorld::new(
        &[(right.clone(), BonePose::default()), (left.clone(), away)],
        &TissueConfig::default(),
    )
    .unwrap();
    for hand in 0..2 {
        world.set_skin(hand, Some(&SkinConfig::default())).unwrap();
        world.hands[hand].drive.retarget(&opening(), 0.3).unwrap();
    }
    let mut alone = [lone(right), lone(left)];
    let options = TissueStepOptions::default();
    let mut worst: f64 = 0.0;
    let mut moved: f64 = 0.0;
    let start = world.skin(0).unwrap().clone();
    for _ in 0..40 {
        world.step(DT, &options);
        for (hand, sim) in alone.iter_mut().enumerate() {
            sim.step(DT, &options);
            let g = skin_gap(world.skin(hand).unwrap(), sim.skin.as_ref().unwrap());
            worst = worst.max(g);
        }
        moved = moved.max(skin_gap(world.skin(0).unwrap(), &start));
    }
    println!(
        "over 0.4 s of opening: the skins move up to {:.1} mm; in the world they stand within {:.2e} \
         mm of the lone hands'",
        moved * 1e3,
        worst * 1e3
    );
    assert!(moved > 0.02, "the fist moved the skin: {moved} m");
    assert!(worst < 1e-6, "{worst} m from the lone hands' skins");
}

/// The median distance (m) from the vertices of `skin`, placed by `root`, to the nearest of
/// `nodes` (m, world frame).
fn median_distance(skin: &SkinSurface, root: BonePose, nodes: &[DVec3]) -> f64 {
    let mut distances: Vec<f64> = skin
        .positions
        .iter()
        .map(|p| {
            let p = root.transform_point(glam::Vec3::from_array(*p).as_dvec3());
            assert!(p.is_finite(), "a skin vertex at {p}");
            nodes
                .iter()
                .map(|n| n.distance(p))
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    distances.sort_by(f64::total_cmp);
    distances[distances.len() / 2]
}

/// The surface nodes of `parts`, each on its bone's pose in `poses` (m).
fn surface<'a>(parts: impl Iterator<Item = &'a TissuePart>, poses: &[BonePose]) -> Vec<DVec3> {
    parts
        .flat_map(|part| {
            let pose = part.bone.map_or(BonePose::default(), |b| poses[b]);
            part.mesh.positions[..part.mesh.surface_count]
                .iter()
                .map(move |&x| pose.transform_point(x))
        })
        .collect()
}

#[test]
fn clasped_hands_keep_each_skin_over_its_own_tissue() {
    let left = BonePose {
        rotation: DQuat::from_rotation_x(PI),
        translation: DVec3::new(0.0, -0.045, 0.0065),
    };
    let right = HandModel::generic();
    let models = [right.clone(), right.mirrored()];
    let mut world = HandWorld::new(
        &[
            (models[0].clone(), BonePose::default()),
            (models[1].clone(), left),
        ],
        &TissueConfig::default(),
    )
    .unwrap();
    for hand in 0..2 {
        world.set_skin(hand, Some(&SkinConfig::default())).unwrap();
        world.hands[hand]
            .drive
            .retarget(&Preset::Grasp.forces(), 0.5)
            .unwrap();
    }
    let options = TissueStepOptions::default();
    let mut across = 0;
    for _ in 0..100 {
        world.step(DT, &options);
        across = across.max(world.contacts_between(0, 1) + world.contacts_between(1, 0));
    }
    assert!(across > 0, "the fingers met");
    for (hand, model) in models.iter().enumerate() {
        let parts = |h: usize| world.slots[h].parts.clone().map(|p| &world.tissue.parts[p]);
        let own = surface(parts(hand), world.poses());
        let other = surface(parts(1 - hand), world.poses());
        let skin = world.skin(hand).unwrap();
        let root = world.root(hand).unwrap();
        let (to_own, to_other) = (
            median_distance(skin, root, &own),
            median_distance(skin, root, &other),
        );
        // The same hand alone, closed by the same forces: its skin over its own tissue.
        let mut alone = HandSimulation::new(model.clone(), Some(&TissueConfig::default()))
            .with_skin(&SkinConfig::default())
            .unwrap();
        alone.drive.retarget(&Preset::Grasp.forces(), 0.5).unwrap();
        for _ in 0..100 {
            alone.step(DT, &options);
        }
        let tissue = alone.tissue.as_ref().unwrap();
        let lone = median_distance(
            alone.skin.as_ref().unwrap(),
            BonePose::default(),
            &surface(tissue.parts.iter(), &alone.poses),
        );
        println!(
            "hand {hand}: half its skin within {:.2} mm of its tissue (alone {:.2} mm), of the \
             other hand's {:.2} mm",
            to_own * 1e3,
            lone * 1e3,
            to_other * 1e3
        );
        assert!(
            (to_own - lone).abs() < 1e-3,
            "hand {hand}: {to_own} m, alone {lone} m"
        );
        assert!(
            to_own < to_other,
            "hand {hand}: {to_own} m against {to_other} m"
        );
    }
}

#[test]
fn a_bad_skin_or_hand_is_refused_by_name() {
    let mut world = HandWorld::new(
        &[(HandModel::generic(), BonePose::default())],
        &TissueConfig::default(),
    )
    .unwrap();
    assert_eq!(
        world.set_skin(1, Some(&SkinConfig::default())),
        Err(WorldError::NoHand(1))
    );
    let bad = SkinConfig {
        triangles: 0,
        ..Default::default()
    };
    let err = world.set_skin(0, Some(&bad)).unwrap_err();
    println!("{err}");
    assert!(matches!(err, WorldError::Skin(_)), "{err}");
    assert!(world.skin(0).is_none(), "the hand keeps no skin");
    world.set_skin(0, Some(&SkinConfig::default())).unwrap();
    assert!(world.skin(0).is_some());
    world.set_skin(0, None).unwrap();
    assert!(world.skin(0).is_none());
}
