//! Headless Bevy App tests with `MinimalPlugins`.

use std::time::Duration;

use bevy::asset::AssetPlugin;
use bevy::prelude::*;
use bevy_hand::plugin::Bone;
use bevy_hand::prelude::*;
use bevy_hand::skeleton::{AngleTable, SolverOptions, solve_hand};

mod common;

use common::app::{headless_app, soft_tissue_count, wait_for_skins};

fn app() -> App {
    headless_app(Duration::from_millis(10), false)
}

/// A headless app with `Assets<Mesh>`, so the mesh upload stage runs.
fn app_with_meshes() -> App {
    headless_app(Duration::from_millis(10), true)
}

/// An App on the real clock that reads the crate's `assets/` folder.
fn app_with_assets() -> App {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        TransformPlugin,
        AssetPlugin {
            file_path: concat!(env!("CARGO_MANIFEST_DIR"), "/assets").into(),
            ..default()
        },
        HandPlugin::default(),
    ));
    app
}

fn spawn_hand(app: &mut App) -> Entity {
    let hand = app.world_mut().spawn(Hand::default()).id();
    app.update();
    hand
}

fn steps(app: &App, hand: Entity) -> u64 {
    app.world().get::<HandStats>(hand).unwrap().steps
}

/// Updates until `n` more fixed steps have run.
fn run_steps(app: &mut App, hand: Entity, n: u64) {
    let target = steps(app, hand) + n;
    let mut guard = 0;
    while steps(app, hand) < target {
        app.update();
        guard += 1;
        assert!(guard < 10 * n + 10, "fixed steps are not running");
    }
}

#[test]
fn spawning_a_hand_creates_29_bones_of_which_14_are_phalanxes() {
    let mut app = app();
    let hand = spawn_hand(&mut app);
    let world = app.world_mut();
    let bones: Vec<_> = world
        .query::<(&Bone, &ChildOf)>()
        .iter(world)
        .map(|(b, c)| (b.hand, c.parent()))
        .collect();
    assert_eq!(bones.len(), 29);
    // Every bone hangs from the hand's palm, which hangs from the hand.
    let palms: Vec<_> = world
        .query::<(Entity, &Palm, &ChildOf)>()
        .iter(world)
        .map(|(e, p, c)| (e, p.hand, c.parent()))
        .collect();
    assert_eq!(palms.len(), 1);
    let (palm, of, parent) = palms[0];
    assert!(of == hand && parent == hand);
    assert!(bones.iter().all(|&(h, p)| h == hand && p == palm));
    assert_eq!(world.query::<&Phalanx>().iter(world).count(), 14);
}

#[test]
fn angles_move_during_a_transition_and_settle_at_the_equilibrium() {
    let mut app = app();
    let hand = spawn_hand(&mut app);
    let target = Preset::Pinch.forces();
    app.world_mut()
        .get_mut::<TendonForces>(hand)
        .unwrap()
        .target = target;
    app.world_mut()
        .get_mut::<TendonForces>(hand)
        .unwrap()
        .transition = 0.2;

    let mut last = 0.0;
    let mut moved = 0;
    for _ in 0..20 {
        run_steps(&mut app, hand, 1);
        let a = app
            .world()
            .get::<JointAngles>(hand)
            .unwrap()
            .get(Digit::Index, DofKind::Pip);
        assert!(a >= last, "PIP must flex monotonically during the ramp");
        if a > last {
            moved += 1;
        }
        last = a;
    }
    assert!(
        moved >= 15,
        "the angle should change on most steps of the ramp, changed on {moved}"
    );
    run_steps(&mut app, hand, 5);
    let expected = solve_hand(
        &HandModel::generic(),
        &target,
        &AngleTable::default(),
        &SolverOptions::default(),
    );
    let got = app.world().get::<JointAngles>(hand).unwrap();
    for d in 0..5 {
        for k in 0..5 {
            assert!((got.angles[d][k] - expected.angles[d][k]).abs() < 1e-9);
        }
    }
    assert!((got.degrees(Digit::Index, DofKind::Pip) - 70.0).abs() < 0.1);

    // The phalanx transforms follow the angles.
    let world = app.world_mut();
    let moved_bones = world
        .query::<(&Phalanx, &Transform)>()
        .iter(world)
        .filter(|(p, t)| p.digit == Digit::Index && p.segment == 2 && t.translation.y < -0.01)
        .count();
    assert_eq!(
        moved_bones, 1,
        "the flexed index distal phalanx sits palmar of the rest pose"
    );
}

#[test]
fn bad_forces_are_rejected_with_a_message_and_the_state_is_kept() {
    let mut app = app();
    let hand = spawn_hand(&mut app);
    let mut good = TendonForces::default().with(Digit::Middle, TendonKind::Fdp, 0.5);
    good.transition = 0.0;
    *app.world_mut().get_mut::<TendonForces>(hand).unwrap() = good.clone();
    run_steps(&mut app, hand, 3);
    let before = app.world().get::<JointAngles>(hand).unwrap().clone();
    for bad in [-3.0, f64::NAN, f64::INFINITY] {
        app.world_mut().get_mut::<TendonForces>(hand).unwrap().set(
            Digit::Ring,
            TendonKind::Ext,
            bad,
        );
        run_steps(&mut app, hand, 2);
        assert_eq!(
            app.world().get::<TendonForces>(hand).unwrap(),
            &good,
            "forces restored"
        );
        assert_eq!(
            app.world().get::<JointAngles>(hand).unwrap(),
            &before,
            "angles kept"
        );
        let messages = app.world().resource::<Messages<HandInputError>>();
        let mut cursor = messages.get_cursor();
        let last = cursor
            .read(messages)
            .last()
            .cloned()
            .expect("an error message");
        assert_eq!(last.hand, hand);
        assert!(last.error.to_string().contains("Ring"), "{}", last.error);
    }
}

#[test]
fn bad_wrist_forces_are_rejected_with_a_message_and_the_state_is_kept() {
    let mut app = app();
    let hand = spawn_hand(&mut app);
    let good = TendonForces::default()
        .with_wrist(WristTendon::Fcu, 8.0)
        .with_transition(0.0);
    *app.world_mut().get_mut::<TendonForces>(hand).unwrap() = good.clone();
    run_steps(&mut app, hand, 3);
    let before = app.world().get::<JointAngles>(hand).unwrap().clone();
    assert!(
        before.wrist[0] > 0.0,
        "FCU flexes the wrist: {:?}",
        before.wrist
    );
    for bad in [-1.0, f64::NAN, f64::NEG_INFINITY] {
        app.world_mut().get_mut::<TendonForces>(hand).unwrap().wrist[WristTendon::Ecrb.index()] =
            bad;
        run_steps(&mut app, hand, 2);
        assert_eq!(app.world().get::<TendonForces>(hand).unwrap(), &good);
        assert_eq!(app.world().get::<JointAngles>(hand).unwrap(), &before);
        let messages = app.world().resource::<Messages<HandInputError>>();
        let mut cursor = messages.get_cursor();
        let last = cursor.read(messages).last().cloned().expect("an error");
        assert!(last.error.to_string().contains("Ecrb"), "{}", last.error);
    }
}

#[test]
fn an_invalid_model_is_rejected_and_the_last_good_model_kept() {
    let mut app = app();
    let hand = spawn_hand(&mut app);
    let mut bad = HandModel::generic();
    bad.digits[1].dofs[0].stiffness = -1.0;
    app.world_mut().get_mut::<Hand>(hand).unwrap().model = bad;
    app.update();
    app.update();
    assert_eq!(
        app.world().get::<Hand>(hand).unwrap().model,
        HandModel::generic()
    );
    let messages = app.world().resource::<Messages<HandInputError>>();
    let mut cursor = messages.get_cursor();
    let errors: Vec<_> = cursor.read(messages).collect();
    assert_eq!(errors.len(), 1);
    assert!(errors[0].error.to_string().contains("stiffness"));
    // Still simulating, with all 29 bones.
    let world = app.world_mut();
    assert_eq!(world.query::<&Bone>().iter(world).count(), 29);
}

#[test]
fn changing_the_model_rebuilds_the_bones() {
    let mut app = app();
    let hand = spawn_hand(&mut app);
    let bigger = HandModel::generic().scaled(0.2, 0.09).unwrap();
    app.world_mut().get_mut::<Hand>(hand).unwrap().model = bigger;
    app.update();
    let world = app.world_mut();
    assert_eq!(
        world.query::<&Bone>().iter(world).count(),
        29,
        "old bones despawned"
    );
}

fn run_fist_and_release(app: &mut App, hand: Entity) -> (JointAngles, Vec<Transform>) {
    for (preset, n) in [(Preset::Fist, 40), (Preset::Rest, 30), (Preset::Point, 25)] {
        app.world_mut()
            .get_mut::<TendonForces>(hand)
            .unwrap()
            .target = preset.forces();
        run_steps(app, hand, n);
    }
    let angles = app.world().get::<JointAngles>(hand).unwrap().clone();
    let world = app.world_mut();
    let mut bones: Vec<(usize, Transform)> = world
        .query::<(&Bone, &Transform)>()
        .iter(world)
        .map(|(b, t)| (b.index, *t))
        .collect();
    bones.sort_by_key(|b| b.0);
    (angles, bones.into_iter().map(|b| b.1).collect())
}

#[test]
fn two_identical_runs_are_bit_identical() {
    let mut a = app();
    let ha = spawn_hand(&mut a);
    let mut b = app();
    let hb = spawn_hand(&mut b);
    let (angles_a, bones_a) = run_fist_and_release(&mut a, ha);
    let (angles_b, bones_b) = run_fist_and_release(&mut b, hb);
    for (x, y) in angles_a
        .angles
        .iter()
        .flatten()
        .zip(angles_b.angles.iter().flatten())
    {
        assert_eq!(x.to_bits(), y.to_bits());
    }
    assert_eq!(bones_a, bones_b);
}

#[test]
fn gravity_flexes_a_relaxed_palm_down_hand_and_not_a_palm_up_one() {
    let mut app = app();
    app.world_mut()
        .resource_mut::<HandSettings>()
        .gravity_enabled = true;
    let down = app.world_mut().spawn(Hand::default()).id();
    // Palm up: the dorsal +Y axis points down the world −Y.
    let up = app
        .world_mut()
        .spawn((
            Hand::default(),
            Transform::from_rotation(Quat::from_rotation_x(std::f32::consts::PI)),
        ))
        .id();
    app.update();
    run_steps(&mut app, down, 5);
    let a_down = app
        .world()
        .get::<JointAngles>(down)
        .unwrap()
        .get(Digit::Middle, DofKind::McpFlexion);
    let a_up = app
        .world()
        .get::<JointAngles>(up)
        .unwrap()
        .get(Digit::Middle, DofKind::McpFlexion);
    assert!(a_down > 0.01, "palm down flexes: {a_down}");
    assert!(a_up < -0.01, "palm up extends: {a_up}");
}

#[test]
fn a_hand_model_loads_from_its_ron_asset() {
    let mut app = app_with_assets();
    let handle: Handle<HandModelAsset> = app
        .world()
        .resource::<AssetServer>()
        .load("hands/generic.hand.ron");
    // Start from a different model so the asset visibly replaces it.
    let small = HandModel::generic().scaled(0.16, 0.07).unwrap();
    let hand = app
        .world_mut()
        .spawn((Hand::new(small), HandModelHandle(handle)))
        .id();
    for _ in 0..500 {
        app.update();
        if app.world().get::<Hand>(hand).unwrap().model == HandModel::generic() {
            return;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    panic!("the asset never loaded");
}

#[test]
fn a_hand_with_tissue_flattens_contacts_in_a_fist_and_uploads_meshes_headless() {
    use bevy::mesh::{Mesh, Mesh3d, VertexAttributeValues};
    let mut app = app_with_meshes();
    let hand = app
        .world_mut()
        .spawn((
            Hand::default(),
            HandTissue::default(),
            TendonForces::default().with_transition(0.3),
        ))
        .id();
    app.update();
    app.update();
    let world = app.world_mut();
    assert_eq!(world.query::<&SoftTissue>().iter(world).count(), 15);
    app.world_mut()
        .get_mut::<TendonForces>(hand)
        .unwrap()
        .target = Preset::Fist.forces();
    let mut contacts = 0;
    for _ in 0..45 {
        run_steps(&mut app, hand, 1);
        let s = app.world().get::<HandStats>(hand).unwrap().tissue;
        contacts = contacts.max(s.contacts);
        assert!(
            s.max_penetration_after <= 0.05e-3,
            "{} mm",
            s.max_penetration_after * 1e3
        );
        // This 0.3 s ramp is faster than the core fist test's 0.4 s: on one early step a small
        // distal pulp has most surface nodes attached or held in contact, so the volume
        // projection, which moves only the free ones, leaves 2.8e-3 (measured). Bounded here;
        // the 1e-3 bound is asserted in tests/tissue.rs.
        assert!(
            s.max_volume_error <= 5e-3,
            "volume error {}",
            s.max_volume_error
        );
    }
    assert!(contacts > 0);
    // The uploaded vertices are the simulated surface nodes.
    app.update();
    let world = app.world_mut();
    let tissue: Vec<(SoftTissue, Handle<Mesh>)> = world
        .query::<(&SoftTissue, &Mesh3d)>()
        .iter(world)
        .map(|(t, m)| (*t, m.0.clone()))
        .collect();
    let meshes = app.world().resource::<Assets<Mesh>>();
    let mut checked = 0;
    for (t, handle) in tissue {
        let mesh = meshes.get(&handle).unwrap();
        let Some(VertexAttributeValues::Float32x3(p)) = mesh.attribute(Mesh::ATTRIBUTE_POSITION)
        else {
            panic!("positions")
        };
        let positions = bevy_hand::plugin::tissue_surface_positions(app.world(), t);
        assert_eq!(p.len(), positions.len());
        for (a, b) in p.iter().zip(&positions) {
            assert_eq!(*a, *b);
        }
        checked += 1;
    }
    assert_eq!(checked, 15);
}

#[test]
fn stage_times_and_tissue_statistics_are_published_as_diagnostics() {
    use bevy::diagnostic::DiagnosticsStore;
    use bevy_hand::plugin::HandDiagnostics;
    let mut app = app();
    let hand = app
        .world_mut()
        .spawn((Hand::default(), HandTissue::default()))
        .id();
    app.update();
    app.world_mut()
        .get_mut::<TendonForces>(hand)
        .unwrap()
        .target = Preset::Fist.forces();
    // New contacts are found while the fist closes; once it holds, they rest and none is new.
    let mut most = 0.0_f64;
    for _ in 0..40 {
        run_steps(&mut app, hand, 1);
        let store = app.world().resource::<DiagnosticsStore>();
        let eq = store
            .get(&HandDiagnostics::EQUILIBRIUM_US)
            .and_then(|d| d.value())
            .unwrap();
        assert!(eq > 0.0);
        let contacts = store
            .get(&HandDiagnostics::CONTACTS)
            .and_then(|d| d.value())
            .unwrap();
        assert_eq!(
            contacts,
            app.world().get::<HandStats>(hand).unwrap().tissue.contacts as f64
        );
        most = most.max(contacts);
    }
    assert!(most > 0.0, "a closing fist has tissue contacts");
}

#[test]
fn the_skin_uploads_in_place_headless_and_keeps_its_buffers() {
    use bevy::mesh::{Mesh, Mesh3d, VertexAttributeValues};
    let mut app = app_with_meshes();
    let hand = app
        .world_mut()
        .spawn((
            Hand::default(),
            HandTissue::default(),
            HandSkin::default(),
            TendonForces::default().with_transition(0.3),
        ))
        .id();
    wait_for_skins(&mut app, &[hand]);
    app.update();
    let world = app.world_mut();
    let (skin, handle) = world
        .query::<(&Skin, &Mesh3d)>()
        .single(world)
        .map(|(s, m)| (*s, m.0.clone()))
        .expect("one skin entity");
    assert_eq!(skin.hand, hand);
    assert!((1800..=2200).contains(&skin.triangles));
    let capacity = |app: &App| {
        let mesh = app.world().resource::<Assets<Mesh>>().get(&handle).unwrap();
        let Some(VertexAttributeValues::Float32x3(p)) = mesh.attribute(Mesh::ATTRIBUTE_POSITION)
        else {
            panic!("positions")
        };
        let Some(VertexAttributeValues::Float32x3(n)) = mesh.attribute(Mesh::ATTRIBUTE_NORMAL)
        else {
            panic!("normals")
        };
        (p.capacity(), n.capacity(), p.clone(), n.clone())
    };
    let (pc, nc, rest, _) = capacity(&app);
    app.world_mut()
        .get_mut::<TendonForces>(hand)
        .unwrap()
        .target = Preset::Fist.forces();
    for _ in 0..30 {
        run_steps(&mut app, hand, 1);
        let (p2, n2, _, _) = capacity(&app);
        assert_eq!((p2, n2), (pc, nc), "buffer capacity changed");
    }
    app.update();
    let (_, _, positions, normals) = capacity(&app);
    let (simulated, _) = bevy_hand::plugin::skin_surface(app.world(), hand).unwrap();
    assert_eq!(positions.len(), simulated.len());
    for (a, b) in positions.iter().zip(simulated) {
        assert_eq!(a, b);
    }
    // The fist moved the skin and the normals are unit length.
    let moved = positions
        .iter()
        .zip(&rest)
        .map(|(a, b)| Vec3::from_array(*a).distance(Vec3::from_array(*b)))
        .fold(0.0f32, f32::max);
    assert!(moved > 0.03, "fingertips travel several cm: {moved} m");
    for n in &normals {
        assert!((Vec3::from_array(*n).length() - 1.0).abs() < 1e-4);
    }
    let stats = app.world().get::<HandStats>(hand).unwrap();
    assert_eq!(stats.skin_triangles, skin.triangles);
    assert!(app.world().get::<HandTimings>(hand).unwrap().skin_us > 0.0);
}

#[test]
fn a_hand_without_skin_has_no_skin_entity() {
    let mut app = app();
    spawn_hand(&mut app);
    app.update();
    let world = app.world_mut();
    assert_eq!(world.query::<&Skin>().iter(world).count(), 0);
}

#[test]
fn a_new_model_replaces_the_skin_and_the_old_one_does_not_linger() {
    let mut app = app_with_meshes();
    let hand = app
        .world_mut()
        .spawn((Hand::default(), HandSkin::default()))
        .id();
    wait_for_skins(&mut app, &[hand]);
    let skins = |app: &mut App| {
        let world = app.world_mut();
        world.query::<&Skin>().iter(world).count()
    };
    assert_eq!(skins(&mut app), 1);
    let generic = HandModel::generic();
    let child = generic
        .scaled(0.8 * generic.hand_length(), 0.8 * generic.hand_breadth())
        .unwrap();
    app.world_mut().get_mut::<Hand>(hand).unwrap().model = child;
    app.update();
    assert_eq!(
        skins(&mut app),
        0,
        "the old skin does not fit the new bones"
    );
    wait_for_skins(&mut app, &[hand]);
    assert_eq!(skins(&mut app), 1);
    // The new skin is the smaller hand's: every vertex within the old hand's reach.
    let (positions, _) = bevy_hand::plugin::skin_surface(app.world(), hand).unwrap();
    let reach = positions
        .iter()
        .map(|p| p[0])
        .fold(f32::NEG_INFINITY, f32::max);
    assert!(
        (reach as f64) < 0.85 * generic.hand_length(),
        "fingertip skin at x = {reach} m"
    );
}

#[test]
fn joint_targets_pose_the_hand_and_write_the_forces_they_take() {
    let mut app = app();
    let hand = spawn_hand(&mut app);
    let targets = JointTargets::default()
        .with_degrees(Digit::Index, DofKind::McpFlexion, 35.0)
        .with_degrees(Digit::Index, DofKind::Pip, 50.0)
        .with_degrees(Digit::Middle, DofKind::Dip, 20.0);
    app.world_mut().entity_mut(hand).insert(targets);
    run_steps(&mut app, hand, 5);
    let angles = app.world().get::<JointAngles>(hand).unwrap();
    let stats = app.world().get::<HandStats>(hand).unwrap();
    let forces = app.world().get::<TendonForces>(hand).unwrap();
    println!(
        "index MCP {:.3}°, PIP {:.3}°, middle DIP {:.3}°; residual {:.2e} rad",
        angles.degrees(Digit::Index, DofKind::McpFlexion),
        angles.degrees(Digit::Index, DofKind::Pip),
        angles.degrees(Digit::Middle, DofKind::Dip),
        stats.target_residual
    );
    assert!(
        stats.target_residual < 1e-4,
        "{} rad",
        stats.target_residual
    );
    assert!((angles.degrees(Digit::Index, DofKind::Pip) - 50.0).abs() < 0.01);
    // The forces the targets took are on the hand, non-negative.
    assert!(forces.target.iter().flatten().all(|f| *f >= 0.0));
    assert!(
        forces.get(Digit::Index, TendonKind::Fdp) + forces.get(Digit::Index, TendonKind::Fds) > 0.0
    );
    // Removed, the hand stays where the targets left it.
    app.world_mut().entity_mut(hand).remove::<JointTargets>();
    run_steps(&mut app, hand, 3);
    let angles = app.world().get::<JointAngles>(hand).unwrap();
    assert!((angles.degrees(Digit::Index, DofKind::Pip) - 50.0).abs() < 0.01);
    // A target that is not a number is an error message, said once; the hand stays.
    app.world_mut()
        .entity_mut(hand)
        .insert(JointTargets::default().with(Digit::Ring, DofKind::Pip, f64::NAN));
    run_steps(&mut app, hand, 1);
    let messages = app.world().resource::<Messages<HandInputError>>();
    let mut cursor = messages.get_cursor();
    let last = cursor
        .read(messages)
        .last()
        .cloned()
        .expect("an error message");
    let text = last.error.to_string();
    assert!(text.contains("Ring") && text.contains("Pip"), "{text}");
    let mut repeats = 0;
    for _ in 0..5 {
        app.update();
        let messages = app.world().resource::<Messages<HandInputError>>();
        repeats += cursor.read(messages).count();
    }
    assert_eq!(repeats, 0, "the rejected targets were reported again");
    let angles = app.world().get::<JointAngles>(hand).unwrap();
    assert!((angles.degrees(Digit::Index, DofKind::Pip) - 50.0).abs() < 0.01);
}

#[test]
fn the_pose_library_loads_as_an_asset_and_a_pose_of_it_holds_the_hand() {
    use bevy_hand::plugin::PoseLibraryAsset;
    let mut app = app_with_assets();
    let handle: Handle<PoseLibraryAsset> = app
        .world()
        .resource::<AssetServer>()
        .load("poses/library.poses.ron");
    let mut library = None;
    for _ in 0..500 {
        app.update();
        if let Some(asset) = app
            .world()
            .resource::<Assets<PoseLibraryAsset>>()
            .get(&handle)
        {
            library = Some(asset.library.clone());
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let library = library.expect("the pose library never loaded");
    assert_eq!(library.poses.len(), 15);
    let pose = library.get("power sphere").expect("power sphere");
    let angles = pose.targets().unwrap();
    let hand = app
        .world_mut()
        .spawn((
            Hand::default(),
            JointTargets {
                angles,
                transition: 0.0,
            },
        ))
        .id();
    // This App runs on the real clock: wait for a few fixed steps.
    for _ in 0..200 {
        app.update();
        if steps(&app, hand) >= 3 {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(steps(&app, hand) >= 3, "fixed steps are not running");
    let stats = app.world().get::<HandStats>(hand).unwrap();
    println!("power sphere held {:.2e} rad off", stats.target_residual);
    assert!(
        stats.target_residual < 1e-4,
        "{} rad",
        stats.target_residual
    );
}

#[test]
fn a_soft_ball_falls_in_the_world_and_a_bad_one_is_an_error_naming_its_field() {
    let mut app = app_with_meshes();
    let hand = app
        .world_mut()
        .spawn((Hand::default(), HandTissue::default()))
        .id();
    app.update();
    let tissue_meshes = soft_tissue_count(&mut app);
    // A negative radius: an error naming it, nothing added, not retried.
    let bad = app
        .world_mut()
        .spawn((
            SoftBall::new(hand, -0.01),
            Transform::from_xyz(0.3, 0.0, 0.0),
        ))
        .id();
    run_steps(&mut app, hand, 2);
    let messages = app.world().resource::<Messages<HandInputError>>();
    let mut cursor = messages.get_cursor();
    let text = cursor
        .read(messages)
        .last()
        .map(|m| m.error.to_string())
        .expect("an error message");
    assert!(text.contains("radius") && text.contains("-0.01"), "{text}");
    assert_eq!(
        soft_tissue_count(&mut app),
        tissue_meshes,
        "the bad ball added nothing"
    );
    app.world_mut().despawn(bad);
    // A good one 30 cm beside the hand falls under the world's gravity (the digits' weight is
    // off), with a mesh of its own; despawned, it and its mesh go.
    let ball = app
        .world_mut()
        .spawn((
            SoftBall::new(hand, 0.02),
            Transform::from_xyz(0.3, 0.0, 0.0),
        ))
        .id();
    run_steps(&mut app, hand, 20);
    assert_eq!(
        soft_tissue_count(&mut app),
        tissue_meshes + 1,
        "the ball has a mesh"
    );
    let y = app.world().get::<Transform>(ball).unwrap().translation.y;
    // ½ g t² over the 0.19 s it has fallen (the first step adds it): 0.18 m.
    println!(
        "a soft ball let go beside the hand fell {:.1} mm in 0.2 s",
        -y * 1e3
    );
    assert!((0.12..0.25).contains(&-y), "fell {y} m");
    app.world_mut().despawn(ball);
    run_steps(&mut app, hand, 2);
    assert_eq!(
        soft_tissue_count(&mut app),
        tissue_meshes,
        "despawned, its mesh went too"
    );
    // Taking the component off a live entity lets the ball go the same way.
    let kept = app
        .world_mut()
        .spawn((
            SoftBall::new(hand, 0.02),
            Transform::from_xyz(0.3, 0.0, 0.0),
        ))
        .id();
    run_steps(&mut app, hand, 2);
    assert_eq!(soft_tissue_count(&mut app), tissue_meshes + 1);
    app.world_mut().entity_mut(kept).remove::<SoftBall>();
    run_steps(&mut app, hand, 2);
    assert_eq!(
        soft_tissue_count(&mut app),
        tissue_meshes,
        "the component removed, the mesh went"
    );
}

#[test]
fn a_soft_ball_dropped_into_the_palm_up_hand_comes_to_rest_in_it() {
    // The plugin's path: the world's gravity reaches the free body through the settings (the
    // digits' weight is off), the ball joins the hand's tissue at its transform, and its
    // transform follows its centre.
    let mut app = app_with_meshes();
    let palm_up = Transform::from_rotation(Quat::from_rotation_x(std::f32::consts::PI));
    let hand = app
        .world_mut()
        .spawn((Hand::default(), HandTissue::default(), palm_up))
        .id();
    app.update();
    // 1 cm over the palm pad (hand frame (50, −50, 0) mm), in the world.
    let above = palm_up.transform_point(Vec3::new(0.05, -0.05, 0.0));
    let ball = app
        .world_mut()
        .spawn((
            SoftBall::new(hand, 0.02),
            Transform::from_translation(above),
        ))
        .id();
    let in_hand = |app: &App| {
        let at = app.world().get::<Transform>(ball).unwrap().translation;
        palm_up.compute_affine().inverse().transform_point3(at)
    };
    let mut trace = Vec::new();
    for _ in 0..4 {
        run_steps(&mut app, hand, 50);
        trace.push(in_hand(&app));
    }
    let moved = trace[3].distance(trace[2]);
    println!(
        "a soft ball dropped into the palm-up hand: at {:.1?} mm (hand frame) after 0.5, 1, \
         1.5, 2 s; moved {:.3} mm in the last 0.5 s",
        trace.iter().map(|p| *p * 1e3).collect::<Vec<_>>(),
        moved * 1e3
    );
    let end = trace[3];
    assert!(end.is_finite());
    assert!(moved < 0.5e-3, "still moving: {} mm", moved * 1e3);
    // In the hand, on its palmar side: not fallen through it, not rolled off it.
    assert!(
        end.y < -0.01 && end.length() < 0.1,
        "the ball is at {end} m"
    );
}
