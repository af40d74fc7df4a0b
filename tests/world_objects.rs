//! A rigid object in a `HandWorld`, held by two hands: each hand's tissue touches it and each
//! hand's bones stop at it, each seeing it in its own frame. A 60 mm ball between a right palm
//! and a left palm turned up under it, both hands closing with the grasp preset's forces: the
//! ball is pushed from both sides, each hand's bones push it at points on its surface, no node
//! enters it or the other hand, no bone of either hand reaches into it, and the pushes sum to
//! the ball's load.

use std::f64::consts::PI;

use bevy_hand::anatomy::{Digit, DofKind, HandModel};
use bevy_hand::contact::ContactObject;
use bevy_hand::simulation::HandWorld;
use bevy_hand::skeleton::{AngleTable, BonePose, Preset, digit_angles};
use bevy_hand::tissue::{TissueConfig, TissueStepOptions};
use glam::{DQuat, DVec3};
use parry3d::shape::SharedShape;

const DT: f64 = 0.01;
const RADIUS: f64 = 0.03;

/// The index's summed flexion (rad).
fn index_flexion(angles: &AngleTable) -> f64 {
    let row = &angles[Digit::Index.index()];
    [DofKind::McpFlexion, DofKind::Pip, DofKind::Dip]
        .iter()
        .map(|k| row[k.index()])
        .sum()
}

/// Both hands close on the ball with the grasp preset's forces over `transition` (s) and hold
/// it for the rest of 1 s; asserts what the module says.
fn hold_a_ball(transition: f64) {
    // The ball of a one-hand power grasp, 55 mm under the right palm; the left hand turned palm
    // up so that the ball sits the same in its palm.
    let centre = DVec3::new(0.08, -0.055, 0.005);
    let left = BonePose {
        rotation: DQuat::from_rotation_x(PI),
        translation: DVec3::new(0.0, -0.11, 0.0),
    };
    let right = HandModel::generic();
    let mut world = HandWorld::new(
        &[(right.mirrored(), left), (right, BonePose::default())],
        &TissueConfig::default(),
    )
    .unwrap();
    let ball = BonePose {
        rotation: DQuat::IDENTITY,
        translation: centre,
    };
    let k = world.add_object(ContactObject::new(SharedShape::ball(RADIUS as f32), ball).unwrap());
    for hand in &mut world.hands {
        hand.drive
            .retarget(&Preset::Grasp.forces(), transition)
            .unwrap();
    }
    let options = TissueStepOptions::default();
    let (mut penetration, mut volume, mut closest) = (0.0_f64, 0.0_f64, f64::INFINITY);
    for _ in 0..100 {
        let stats = world.step(DT, &options);
        penetration = penetration.max(stats.max_penetration_after);
        volume = volume.max(stats.max_volume_error);
        // Every bone's origin (its joint).
        for slot in &world.slots {
            for b in slot.bones.clone() {
                closest = closest.min(world.poses()[b].translation.distance(centre) - RADIUS);
            }
        }
    }
    let load = world.object_loads()[k];
    let pushes = world.tissue.object_pushes();
    let (above, below) = pushes
        .iter()
        .filter(|p| p.object == k)
        .fold((0, 0), |(a, b), p| {
            if p.point.y > centre.y {
                (a + 1, b)
            } else {
                (a, b + 1)
            }
        });
    let sum: DVec3 = pushes
        .iter()
        .filter(|p| p.object == k)
        .map(|p| p.force)
        .sum();
    // Each hand's bones push the ball where the ball is in its frame: every barrier's point
    // on the object, carried into the world, lies on the ball's surface.
    let mut barriers = [0; 2];
    let mut off_surface: f64 = 0.0;
    for (h, hand) in world.hands.iter().enumerate() {
        let root = world.root(h).unwrap();
        for (digit, digit_load) in hand.model.digits.iter().zip(&hand.loads) {
            for push in digit_load.barrier_forces(&digit_angles(digit, &hand.angles)) {
                if push.push <= 0.0 || push.object != k {
                    continue;
                }
                barriers[h] += 1;
                let on = root.transform_point(hand.model.side.mirror(push.surface));
                off_surface = off_surface.max((on.distance(centre) - RADIUS).abs());
            }
        }
    }
    let flexion = [0, 1].map(|h| index_flexion(&world.hands[h].angles).to_degrees());
    println!(
        "closing over {transition} s, ball held: {above} pushes from above, {below} from below, the bones' {barriers:?} \
         pushing {:.3} N, their points on the ball within {:.1e} mm of its surface; net {:.3} \
         N, the pushes summing to it within {:.1e} N; index flexion {:.1}° and {:.1}°; \
         penetration {:.4} mm, volume error {:.1e}; the bones' origins at least {:.1} mm \
         outside the ball",
        load.bone_push,
        off_surface * 1e3,
        load.force.length(),
        (sum - load.force).length(),
        flexion[0],
        flexion[1],
        penetration * 1e3,
        volume,
        closest * 1e3
    );
    assert!(above > 0 && below > 0, "both hands push the ball");
    assert!(
        barriers[0] > 0 && barriers[1] > 0,
        "both hands' bones stop at it"
    );
    assert!(off_surface < 1e-6, "a barrier {off_surface} m off the ball");
    assert!(penetration <= 5e-5, "{penetration} m");
    assert!(volume <= 1e-3, "{volume}");
    assert!(closest > 0.0, "a bone reached {closest} m into the ball");
    assert!((sum - load.force).length() <= 1e-9 * load.force.length().max(1.0));
}

#[test]
fn two_hands_hold_a_ball_between_their_palms() {
    hold_a_ball(0.4);
}

#[test]
#[ignore = "fails: closing over 0.5 s, the fingers of the two hands rest on each other beside \
            the ball until the transition ends, then let go of each other in one step, and the \
            joints of one finger jump 39 mm, from 22 mm outside the ball to 16 mm inside it, \
            before its bones have barriers there"]
fn two_hands_closing_more_slowly_hold_the_ball_too() {
    hold_a_ball(0.5);
}
