//! Tissue contact start and end messages in a headless App.

use std::collections::BTreeSet;

use std::time::Duration;

use bevy::prelude::*;
use bevy_hand::plugin::{TissueContactEnded, TissueContactStarted};
use bevy_hand::prelude::*;
use bevy_hand::skeleton::BoneId;

mod common;

use common::app::headless_app;

#[test]
fn a_fist_starts_tissue_contacts_and_opening_the_hand_ends_them() {
    let mut app = headless_app(Duration::from_millis(10), false);
    let hand = app
        .world_mut()
        .spawn((
            Hand::default(),
            HandTissue::default(),
            TendonForces::default().with_transition(0.3),
        ))
        .id();
    app.update();
    let tissue: Vec<(Entity, SoftTissue)> = {
        let world = app.world_mut();
        world
            .query::<(Entity, &SoftTissue)>()
            .iter(world)
            .map(|(e, t)| (e, *t))
            .collect()
    };
    let mut touching: BTreeSet<[Entity; 2]> = BTreeSet::new();
    let mut ever: Vec<[Option<BoneId>; 2]> = Vec::new();
    let drain = |app: &mut App,
                 touching: &mut BTreeSet<[Entity; 2]>,
                 ever: &mut Vec<[Option<BoneId>; 2]>| {
        let started: Vec<TissueContactStarted> = app
            .world_mut()
            .resource_mut::<Messages<TissueContactStarted>>()
            .drain()
            .collect();
        for m in started {
            assert_eq!(m.hand, hand);
            for e in m.tissue {
                assert!(tissue.iter().any(|(t, _)| *t == e), "a SoftTissue entity");
            }
            assert!(touching.insert(m.tissue), "started twice: {m:?}");
            ever.push(m.bones);
        }
        let ended: Vec<TissueContactEnded> = app
            .world_mut()
            .resource_mut::<Messages<TissueContactEnded>>()
            .drain()
            .collect();
        for m in ended {
            assert!(touching.remove(&m.tissue), "ended without a start: {m:?}");
        }
    };
    app.world_mut()
        .get_mut::<TendonForces>(hand)
        .unwrap()
        .target = Preset::Fist.forces();
    for _ in 0..60 {
        app.update();
        drain(&mut app, &mut touching, &mut ever);
    }
    assert!(!touching.is_empty(), "a fist presses pulps together");
    // The fingertip pulps meet the palm pad (bone None) in a fist.
    assert!(
        ever.iter().any(|b| b.contains(&None)),
        "pairs seen: {ever:?}"
    );
    app.world_mut()
        .get_mut::<TendonForces>(hand)
        .unwrap()
        .target = Preset::Extend.forces();
    for _ in 0..80 {
        app.update();
        drain(&mut app, &mut touching, &mut ever);
    }
    assert!(
        touching.is_empty(),
        "still touching when open: {touching:?}"
    );
}
