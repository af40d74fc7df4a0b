//! The generic hand model: structure, validation, RON, scaling, mirroring and bone meshes.

use std::collections::HashMap;

use bevy_hand::anatomy::{Digit, DofKind, HandModel, HandModelReadError, ModelError, Side};
use bevy_hand::geometry::{BONE_TRIANGLES, bone_meshes};
use bevy_hand::skeleton::{
    AngleTable, BoneId, BonePose, Preset, SolverOptions, bone_layout, digit_kinematics, pose_hand,
    solve_hand,
};

#[test]
fn generic_hand_has_29_bones_20_dofs_and_25_tendons() {
    let m = HandModel::generic();
    m.validate().unwrap();
    assert_eq!(m.bone_count(), 29);
    assert_eq!(m.fixed_bones.len(), 10, "8 carpals + radius + ulna");
    assert_eq!(m.dof_count(), 4 * 4 + 4, "the thumb: CMC 2, MCP, IP");
    let tendons: usize = m.digits.iter().map(|d| d.tendons.len()).sum();
    assert_eq!(tendons, 4 * 5 + 5);
    // Bone lengths from Buryanov & Kotiuk 2010, Table I (index: 68.12, 39.78, 22.38, 15.82 mm).
    let index = m.digit(Digit::Index);
    assert!((index.metacarpal.length - 0.06812).abs() < 1e-12);
    assert!((index.phalanges[2].length - 0.01582).abs() < 1e-12);
    let pip = &index.dofs[index.dof_index(DofKind::Pip).unwrap()];
    assert!((pip.limits.max - 100f64.to_radians()).abs() < 1e-12);
}

#[test]
fn generic_hand_has_realistic_size() {
    let m = HandModel::generic();
    let (l, b) = (m.hand_length(), m.hand_breadth());
    // Adult hands: length 0.17–0.20 m, breadth 0.075–0.09 m.
    assert!((0.17..0.20).contains(&l), "hand length {l}");
    assert!((0.075..0.09).contains(&b), "hand breadth {b}");
}

fn expect_err(m: &HandModel) -> ModelError {
    m.validate().expect_err("the model should be rejected")
}

#[test]
fn validation_names_the_field_and_value() {
    let base = HandModel::generic();

    let mut m = base.clone();
    m.digits[1].dofs[2].limits.min = 1.0;
    m.digits[1].dofs[2].limits.max = 0.5;
    let e = expect_err(&m);
    assert!(matches!(e, ModelError::InvertedLimits { .. }), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("digits[1] (index).dofs[2] (PIP).limits"),
        "{text}"
    );
    assert!(text.contains("min 1 rad > max 0.5 rad"), "{text}");

    let mut m = base.clone();
    m.digits[2].dofs[0].limits.max = 4.0;
    assert!(matches!(expect_err(&m), ModelError::LimitOutOfRange { value, .. } if value == 4.0));

    for k in [0.0, -0.02] {
        let mut m = base.clone();
        m.digits[3].dofs[3].stiffness = k;
        let e = expect_err(&m);
        assert!(
            matches!(e, ModelError::NonPositiveStiffness { value, .. } if value == k),
            "{e}"
        );
        assert!(
            e.to_string()
                .contains("digits[3] (ring).dofs[3] (DIP).stiffness")
        );
    }

    let mut m = base.clone();
    m.digits[0].phalanges[1].length = f64::NAN;
    let e = expect_err(&m);
    assert!(matches!(e, ModelError::NonFinite { .. }), "{e}");
    assert!(
        e.to_string()
            .contains("digits[0] (thumb).phalanges[1].length")
    );

    let mut m = base.clone();
    m.digits[4].metacarpal.length = -0.05;
    let e = expect_err(&m);
    assert!(
        matches!(e, ModelError::NonPositiveLength { value, .. } if value == -0.05),
        "{e}"
    );

    let mut m = base.clone();
    m.digits.remove(2);
    assert!(matches!(expect_err(&m), ModelError::BadStructure { .. }));

    let mut m = base.clone();
    m.digits[2] = m.digits[3].clone();
    let e = expect_err(&m);
    assert!(
        matches!(
            e,
            ModelError::MissingDigit {
                index: 2,
                expected: Digit::Middle,
                ..
            }
        ),
        "{e}"
    );

    let mut m = base.clone();
    m.digits[1].tendons[0].moment_arms.pop();
    assert!(matches!(expect_err(&m), ModelError::BadStructure { .. }));

    let mut m = base.clone();
    m.digits[1].metacarpal.dorsal = m.digits[1].metacarpal.axis;
    assert!(matches!(
        expect_err(&m),
        ModelError::DegenerateDirection { .. }
    ));

    // A CMC DOF turns the metacarpal, so it must carry every phalanx (segment 0).
    let mut m = base.clone();
    m.digits[0].dofs[0].segment = 1;
    let e = expect_err(&m);
    assert!(
        matches!(&e, ModelError::BadStructure { field, .. } if field == "digits[0] (thumb).dofs[0] (CMC).segment"),
        "{e}"
    );
}

#[test]
fn the_shipped_ron_asset_is_the_generic_hand() {
    let text = std::fs::read_to_string("assets/hands/generic.hand.ron").unwrap();
    let loaded = HandModel::from_ron(&text).unwrap();
    assert_eq!(loaded, HandModel::generic());
    assert_eq!(
        HandModel::from_ron(&HandModel::generic().to_ron()).unwrap(),
        HandModel::generic()
    );
}

#[test]
fn malformed_ron_reports_the_position() {
    let text = HandModel::generic()
        .to_ron()
        .replacen("stiffness:", "stifness:", 1);
    match HandModel::from_ron(&text) {
        Err(HandModelReadError::Parse(e)) => {
            let msg = e.to_string();
            assert!(msg.contains("stifness"), "{msg}");
            assert!(e.span.start.line > 1, "{msg}");
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
    let text = HandModel::generic()
        .to_ron()
        .replacen("stiffness: 0.04", "stiffness: -0.04", 1);
    assert!(matches!(
        HandModel::from_ron(&text),
        Err(HandModelReadError::Invalid(
            ModelError::NonPositiveStiffness { .. }
        ))
    ));
}

#[test]
fn scaling_fits_length_and_breadth() {
    let g = HandModel::generic();
    let (l, b) = (g.hand_length(), g.hand_breadth());
    let same = g.scaled(l, b).unwrap();
    for (a, c) in same.digits.iter().zip(&g.digits) {
        for (p, q) in a.phalanges.iter().zip(&c.phalanges) {
            assert!((p.length - q.length).abs() < 1e-12);
        }
    }
    let big = g.scaled(1.1 * l, 1.05 * b).unwrap();
    assert!(
        (big.hand_length() / (1.1 * l) - 1.0).abs() < 0.01,
        "{}",
        big.hand_length()
    );
    assert!(
        (big.hand_breadth() / (1.05 * b) - 1.0).abs() < 0.01,
        "{}",
        big.hand_breadth()
    );
    let ratio =
        big.digit(Digit::Middle).phalanges[1].length / g.digit(Digit::Middle).phalanges[1].length;
    assert!((ratio - 1.1).abs() < 1e-9);
    assert!(matches!(
        g.scaled(-0.1, b),
        Err(ModelError::NonPositiveLength { .. })
    ));
    assert!(matches!(
        g.scaled(l, f64::NAN),
        Err(ModelError::NonFinite { .. })
    ));
}

fn poses(m: &HandModel, angles: &AngleTable) -> Vec<BonePose> {
    let mut out = vec![BonePose::default(); m.bone_count()];
    pose_hand(m, angles, &mut out);
    out
}

#[test]
fn a_left_hand_is_the_mirror_of_a_right_hand() {
    let right = HandModel::generic();
    let left = right.mirrored();
    assert_eq!(left.side, Side::Left);
    let angles = solve_hand(
        &right,
        &Preset::Pinch.forces(),
        &AngleTable::default(),
        &SolverOptions::default(),
    )
    .angles;
    let (pr, pl) = (poses(&right, &angles), poses(&left, &angles));
    for (r, l) in pr.iter().zip(&pl) {
        for p in [glam::DVec3::ZERO, glam::DVec3::new(0.01, 0.004, 0.003)] {
            let a = r.transform_point(p);
            let b = l.transform_point(glam::DVec3::new(p.x, p.y, -p.z));
            assert!((a - glam::DVec3::new(b.x, b.y, -b.z)).length() < 1e-12);
        }
    }
}

#[test]
fn flexion_moves_fingertips_palmar_and_abduction_moves_them_ulnar() {
    let m = HandModel::generic();
    let tip = |angles: &AngleTable| {
        let p = poses(&m, angles);
        let layout = bone_layout(&m);
        let i = layout
            .iter()
            .position(|&b| b == BoneId::Phalanx(Digit::Index, 2))
            .unwrap();
        p[i].transform_point(glam::DVec3::X * m.digit(Digit::Index).phalanges[2].length)
    };
    let rest = tip(&AngleTable::default());
    let mut a = AngleTable::default();
    a[1][DofKind::Pip.index()] = 0.5;
    assert!(
        tip(&a).y < rest.y - 0.005,
        "flexion must move the tip towards −Y"
    );
    let mut a = AngleTable::default();
    a[1][DofKind::McpAbduction.index()] = 0.2;
    assert!(
        tip(&a).z > rest.z + 0.005,
        "abduction must move the tip towards +Z"
    );
}

#[test]
fn the_thumb_cmc_turns_the_metacarpal_across_the_palm_and_away_from_it() {
    // CMC flexion moves the thumb tip ulnar (+Z) in the palm's plane; palmar abduction moves
    // it palmar (−Y), away from the palm; both move the metacarpal, whose base stays put.
    let m = HandModel::generic();
    let layout = bone_layout(&m);
    let bone = |id: BoneId| layout.iter().position(|&b| b == id).unwrap();
    let thumb = m.digit(Digit::Thumb);
    let tip = |angles: &AngleTable| {
        let p = poses(&m, angles);
        let distal = p[bone(BoneId::Phalanx(Digit::Thumb, 1))];
        (
            distal.transform_point(glam::DVec3::X * thumb.phalanges[1].length),
            p[bone(BoneId::Metacarpal(Digit::Thumb))].translation,
        )
    };
    let (rest, base) = tip(&AngleTable::default());
    let mut a = AngleTable::default();
    a[0][DofKind::CmcFlexion.index()] = 0.3;
    let (flexed, flexed_base) = tip(&a);
    assert!(flexed.z > rest.z + 0.02, "CMC flexion: {rest} → {flexed}");
    assert!(
        flexed_base.distance(base) < 1e-12,
        "the CMC turns about the base"
    );
    let mut a = AngleTable::default();
    a[0][DofKind::CmcAbduction.index()] = 0.3;
    let (abducted, _) = tip(&a);
    assert!(
        abducted.y < rest.y - 0.02,
        "CMC abduction: {rest} → {abducted}"
    );
}

#[test]
fn bone_meshes_are_closed_200_triangle_surfaces() {
    for model in [HandModel::generic(), HandModel::generic().mirrored()] {
        let meshes = bone_meshes(&model);
        assert_eq!(meshes.len(), 29);
        let total: usize = meshes.iter().map(|m| m.triangle_count()).sum();
        assert_eq!(BONE_TRIANGLES, 200);
        assert_eq!(total, 29 * 200, "about 6000 triangles in all (paper §2.2)");
        for mesh in &meshes {
            // Closed and consistently oriented: every directed edge appears once, and its
            // reverse once.
            let mut edges: HashMap<(u32, u32), usize> = HashMap::new();
            for t in mesh.indices.chunks_exact(3) {
                for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                    *edges.entry((a, b)).or_default() += 1;
                }
            }
            for (&(a, b), &n) in &edges {
                assert_eq!(n, 1);
                assert_eq!(edges.get(&(b, a)), Some(&1));
            }
            assert!(
                mesh.signed_volume() > 0.0,
                "outward winding gives positive volume"
            );
        }
    }
}

#[test]
fn the_pinch_preset_brings_the_thumb_and_index_pads_together() {
    use bevy_hand::skeleton::{digit_angles, digit_kinematics};
    let m = HandModel::generic();
    let a = solve_hand(
        &m,
        &Preset::Pinch.forces(),
        &AngleTable::default(),
        &SolverOptions::default(),
    )
    .angles;
    let pad = |digit: Digit| {
        let d = m.digit(digit);
        let k = digit_kinematics(d, &digit_angles(d, &a));
        let distal = &k.bones[k.bone_count - 1];
        // The pulp: a little behind the bone tip, on the palmar (−Y) side of the distal bone.
        k.tip + distal.rotation * glam::DVec3::new(-0.004, -0.0055, 0.0)
    };
    let gap = (pad(Digit::Thumb) - pad(Digit::Index)).length();
    assert!(gap < 0.003, "pads {gap} m apart");
    let deg = |d: Digit, k: DofKind| a[d.index()][k.index()].to_degrees();
    assert!((deg(Digit::Index, DofKind::McpFlexion) - 54.0).abs() < 0.1);
    assert!((deg(Digit::Index, DofKind::Pip) - 70.0).abs() < 0.1);
    assert!((deg(Digit::Thumb, DofKind::Ip) - 28.65).abs() < 0.1);
}

/// A hand whose thumb and index hinge about oblique axes (rad), as the thumb's do.
fn tilted_hand(tilt: f64) -> HandModel {
    let mut m = HandModel::generic();
    for digit in [0, 1] {
        for dof in &mut m.digits[digit].dofs {
            dof.axis_tilt = tilt;
        }
    }
    m
}

#[test]
fn a_tilted_hinge_turns_the_bone_about_its_length_as_it_bends() {
    // A hinge leaning θ from square to the bone keeps the bone at the angle (π/2 − θ) from its
    // axis however far it turns: the bone sweeps a cone about the axis, not a plane, so it
    // turns about its own length as it bends. Square (θ = 0) it stays in the flexion plane.
    let m = tilted_hand(0.3);
    m.validate().unwrap();
    let index = m.digit(Digit::Index);
    let pip = index.dof_index(DofKind::Pip).unwrap();
    for angle in [0.0, 0.4, 1.2] {
        let mut a = [0.0; 4];
        a[pip] = angle;
        let k = digit_kinematics(index, &a);
        let middle = k.bones[2].rotation * glam::DVec3::X;
        let axis = k.axes[pip];
        assert!(
            (middle.dot(axis) - 0.3f64.sin()).abs() < 1e-12,
            "at {angle} rad: {}",
            middle.dot(axis)
        );
    }
    let square = digit_kinematics(HandModel::generic().digit(Digit::Index), &{
        let mut a = [0.0; 4];
        a[pip] = 1.2;
        a
    });
    let middle = square.bones[2].rotation * glam::DVec3::X;
    assert!(middle.dot(square.axes[pip]).abs() < 1e-12);
}

#[test]
fn a_tilted_dof_s_axis_is_the_axis_its_bones_turn_about() {
    // The contact loads' torques are axis · (lever × force): the axis must be the motion's.
    // The fingertip's velocity for each DOF, by central differences, is axis × (tip − pivot).
    let m = tilted_hand(-0.4);
    for digit in [Digit::Thumb, Digit::Index] {
        let model = m.digit(digit);
        let a = [0.3, -0.1, 0.6, 0.4];
        let k = digit_kinematics(model, &a);
        for j in 0..model.dofs.len() {
            let h = 1e-6;
            let (mut up, mut down) = (a, a);
            up[j] += h;
            down[j] -= h;
            let numeric =
                (digit_kinematics(model, &up).tip - digit_kinematics(model, &down).tip) / (2.0 * h);
            let analytic = k.axes[j].cross(k.tip - k.pivots[j]);
            assert!(
                (numeric - analytic).length() < 1e-7,
                "{digit:?} DOF {j}: {numeric} vs {analytic}"
            );
        }
    }
}

#[test]
fn a_tilt_past_square_or_not_finite_is_rejected_naming_the_dof() {
    let mut m = HandModel::generic();
    m.digits[0].dofs[2].axis_tilt = 2.0;
    let e = expect_err(&m);
    assert!(
        matches!(&e, ModelError::TiltOutOfRange { field, value } if field == "digits[0] (thumb).dofs[2] (MCP).axis_tilt" && *value == 2.0),
        "{e}"
    );
    m.digits[0].dofs[2].axis_tilt = f64::NAN;
    assert!(matches!(expect_err(&m), ModelError::NonFinite { .. }));
    // A left hand of oblique axes is still the mirror of the right.
    let right = tilted_hand(0.25);
    let left = right.mirrored();
    let mut angles = AngleTable::default();
    angles[0][DofKind::CmcFlexion.index()] = 0.5;
    angles[1][DofKind::Pip.index()] = 0.8;
    for (r, l) in poses(&right, &angles).iter().zip(&poses(&left, &angles)) {
        let a = r.transform_point(glam::DVec3::new(0.01, 0.004, 0.003));
        let b = l.transform_point(glam::DVec3::new(0.01, 0.004, -0.003));
        assert!((a - glam::DVec3::new(b.x, b.y, -b.z)).length() < 1e-12);
    }
}

/// Hand sizes that drive memory (the skin's grid and the tissue are built at resolutions set in
/// metres) are checked against a documented range, naming the field: a 5 m hand is an error,
/// not a 28 GB allocation, and a zero-length hand is an error, not a degenerate simulation.
#[test]
fn hand_sizes_outside_the_documented_range_are_named_errors() {
    use bevy_hand::anatomy::{HAND_BREADTH_RANGE, HAND_LENGTH_RANGE};
    let g = HandModel::generic();
    assert!(HAND_LENGTH_RANGE.contains(&g.hand_length()));
    assert!(HAND_BREADTH_RANGE.contains(&g.hand_breadth()));
    match g.scaled(5.0, 2.0) {
        Err(ModelError::SizeOutOfRange { field, value, .. }) => {
            assert_eq!((field.as_str(), value), ("hand length", 5.0));
        }
        other => panic!("a 5 m hand: {other:?}"),
    }
    match g.scaled(0.18, 2.0) {
        Err(ModelError::SizeOutOfRange { field, value, .. }) => {
            assert_eq!((field.as_str(), value), ("hand breadth", 2.0));
        }
        other => panic!("a 2 m breadth: {other:?}"),
    }
    assert!(matches!(
        g.scaled(0.0, 0.08),
        Err(ModelError::NonPositiveLength { .. })
    ));
    assert!(matches!(
        g.scaled(0.01, 0.08),
        Err(ModelError::SizeOutOfRange { .. })
    ));
    // A custom model whose middle finger is 3 m long fails validation by its hand length.
    let mut long = g.clone();
    long.digits[Digit::Middle.index()].phalanges[0].length = 3.0;
    let message = long.validate().unwrap_err().to_string();
    assert!(message.contains("hand_length"), "{message}");
}
