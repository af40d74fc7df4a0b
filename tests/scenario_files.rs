//! The scenario files the crate ships read in the format the runner (`examples/simulate`) and
//! the viewers play, and a two-hand scenario does what its file says: its second hand stands
//! where the file puts it, each hand follows its own keyframes, and the hands touch within the
//! bounds (no penetration, volume within 1e-3).

#[path = "../examples/common/rng.rs"]
mod rng;
#[path = "../examples/common/scenario.rs"]
mod scenario;

use std::path::{Path, PathBuf};

use bevy_hand::anatomy::{Digit, Side};
use bevy_hand::simulation::HandWorld;
use bevy_hand::skeleton::{BoneId, BonePose};
use scenario::{Scenario, apply_due, timeline};

/// Every `.ron` file under `dir`, sorted.
fn scenario_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).expect("the scenario folder") {
        let path = entry.expect("an entry").path();
        if path.is_dir() {
            out.extend(scenario_files(&path));
        } else if path.extension().is_some_and(|e| e == "ron") {
            out.push(path);
        }
    }
    out.sort();
    out
}

fn read(path: &Path) -> Scenario {
    let text = std::fs::read_to_string(path).expect("readable");
    ron::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn every_shipped_scenario_reads() {
    let files = scenario_files(Path::new("assets/scenarios"));
    assert!(files.len() >= 20, "found {} scenario files", files.len());
    for path in &files {
        let s = read(path);
        let model = s
            .model
            .model()
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        timeline(&s.keyframes, s.random.as_ref(), &model, s.duration)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        for (k, object) in s.objects.iter().enumerate() {
            object
                .validate(k)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        }
        if let Some(second) = &s.second_hand {
            second
                .root()
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        }
    }
}

/// Steps a two-hand scenario file as the runner does, for at most `seconds` (s) or until the
/// hands have touched for 0.1 s; returns the most nodes of one hand resting on the other,
/// and how many of the first hand's index rest on the second at the end.
fn play(file: &str, seconds: f64) -> (usize, usize) {
    let s = read(Path::new(file));
    let second = s.second_hand.as_ref().expect("a second hand");
    assert_eq!(second.side, Side::Left, "{file}");
    let model = s.model.model().unwrap();
    let other = model.clone().with_side(second.side);
    let root = second.root().unwrap();
    let keyframes = [
        timeline(&s.keyframes, s.random.as_ref(), &model, s.duration).unwrap(),
        timeline(
            &second.keyframes,
            second.random.as_ref(),
            &other,
            s.duration,
        )
        .unwrap(),
    ];
    let mut world = HandWorld::new(
        &[(model, BonePose::default()), (other, root)],
        &s.settings.tissue_config(),
    )
    .unwrap();
    assert_eq!(world.root(1), Some(root), "{file}");
    let options = s.settings.step_options();
    let (mut next, mut most, mut touching) = ([0, 0], 0, 0);
    for step in 0..(seconds / s.dt).round() as usize {
        let time = step as f64 * s.dt;
        for hand in 0..2 {
            apply_due(
                &mut world.hands[hand],
                &keyframes[hand],
                &mut next[hand],
                time,
                "keyframes",
            )
            .unwrap();
        }
        let stats = world.step(s.dt, &options);
        assert!(
            stats.max_penetration_after <= 5e-5,
            "{file}, step {step}: {} mm",
            stats.max_penetration_after * 1e3
        );
        assert!(stats.max_volume_error <= 1e-3, "{file}, step {step}");
        let across = world.contacts_between(0, 1) + world.contacts_between(1, 0);
        most = most.max(across);
        touching = if across > 0 { touching + 1 } else { 0 };
        if touching >= 10 {
            println!("{file}: touching from step {}", step + 1 - touching);
            break;
        }
    }
    // Both hands took their keyframes.
    assert_eq!(next, [keyframes[0].len(), keyframes[1].len()], "{file}");
    (most, on_other(&world, Digit::Index))
}

/// Surface nodes of the first hand's `digit` resting on the second hand.
fn on_other(world: &HandWorld, digit: Digit) -> usize {
    let (own, other) = (&world.slots[0], &world.slots[1]);
    own.parts
        .clone()
        .filter(|&p| matches!(world.tissue.parts[p].id, Some(BoneId::Phalanx(d, _)) if d == digit))
        .map(|p| {
            let (part, surface) = (&world.tissue.parts[p], &world.tissue.collision.surfaces[p]);
            (0..part.constraints.len())
                .filter(|&i| {
                    part.constraints[i].is_contact()
                        && surface
                            .resting_surface(i)
                            .is_some_and(|q| other.parts.contains(&q))
                })
                .count()
        })
        .sum()
}

#[test]
fn the_two_hand_press_scenario_brings_the_index_onto_the_other_palm() {
    let (most, index) = play("assets/scenarios/two_hands/press.ron", 1.0);
    println!("press: {most} nodes across, {index} of the right index");
    assert!(index > 0, "the index reached the palm");
}

#[test]
fn the_two_hand_clasp_scenario_closes_the_fingers_on_each_other() {
    let (most, _) = play("assets/scenarios/two_hands/clasp.ron", 1.0);
    println!("clasp: {most} nodes across");
    assert!(most > 0, "the fingers met");
}
