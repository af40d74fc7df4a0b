//! The skin: closed and manifold at rest and in a fist, over the tissue, on budget.

use bevy_hand::anatomy::{HandModel, Side};
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::{Preset, pose_of};
use bevy_hand::skin::{
    SkinConfig, SkinError, SkinSurface, check_topology, closest_on_triangle, winding_number,
};
use bevy_hand::tissue::{TissueConfig, TissueStepOptions};
use glam::{DVec3, Vec3};

fn hand_with_skin(model: HandModel, triangles: usize) -> HandSimulation {
    HandSimulation::new(model, Some(&TissueConfig::default()))
        .with_skin(&SkinConfig {
            triangles,
            ..Default::default()
        })
        .expect("the default skin builds")
}

fn skin(sim: &HandSimulation) -> &SkinSurface {
    sim.skin.as_ref().unwrap()
}

fn assert_closed_manifold(s: &SkinSurface, label: &str) {
    let t = check_topology(&s.template.indices, s.positions.len());
    assert!(t.is_watertight_manifold(), "{label}: {t:?}");
    assert_eq!(t.euler_characteristic(), 2, "{label}: genus 0, {t:?}");
}

/// Smallest triangle area (m²) and whether every position and normal is finite.
fn geometry_health(s: &SkinSurface) -> (f64, bool) {
    let p = |i: u32| Vec3::from_array(s.positions[i as usize]).as_dvec3();
    let min_area = s
        .template
        .indices
        .chunks_exact(3)
        .map(|t| 0.5 * (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0])).length())
        .fold(f64::INFINITY, f64::min);
    let finite = s
        .positions
        .iter()
        .chain(&s.normals)
        .all(|v| v.iter().all(|x| x.is_finite()));
    (min_area, finite)
}

fn skin_volume(s: &SkinSurface) -> f64 {
    let p = |i: u32| Vec3::from_array(s.positions[i as usize]).as_dvec3();
    s.template
        .indices
        .chunks_exact(3)
        .map(|t| p(t[0]).dot(p(t[1]).cross(p(t[2]))))
        .sum::<f64>()
        / 6.0
}

/// Distance (m) from `q` to the skin surface.
fn distance_to_skin(s: &SkinSurface, q: DVec3) -> f64 {
    let p = |i: u32| Vec3::from_array(s.positions[i as usize]).as_dvec3();
    s.template
        .indices
        .chunks_exact(3)
        .map(|t| {
            let [a, b, c] = [p(t[0]), p(t[1]), p(t[2])];
            let w = closest_on_triangle(q, a, b, c);
            q.distance(a * w[0] + b * w[1] + c * w[2])
        })
        .fold(f64::INFINITY, f64::min)
}

/// For every tissue surface node: inside the skin (winding number ≥ ½) or, if outside, how
/// far (m). Returns (nodes, outside, worst distance outside).
fn tissue_outside_skin(sim: &HandSimulation) -> (usize, usize, f64) {
    let s = skin(sim);
    let tissue = sim.tissue.as_ref().unwrap();
    let (mut nodes, mut outside, mut worst) = (0, 0, 0.0f64);
    for part in &tissue.parts {
        let pose = pose_of(&sim.poses, part.bone);
        for p in &part.mesh.positions[..part.mesh.surface_count] {
            let q = pose.transform_point(*p);
            nodes += 1;
            if winding_number(&s.positions, &s.template.indices, q) < 0.5 {
                outside += 1;
                let d = distance_to_skin(s, q);
                if d > 0.5e-3 {
                    println!(
                        "  outside by {:.2} mm: part {:?}, rest {:?}",
                        d * 1e3,
                        part.id,
                        p
                    );
                }
                worst = worst.max(d);
            }
        }
    }
    (nodes, outside, worst)
}

fn run_fist(sim: &mut HandSimulation, steps: usize) {
    sim.drive.retarget(&Preset::Fist.forces(), 0.4).unwrap();
    let options = TissueStepOptions::default();
    for _ in 0..steps {
        sim.step(0.01, &options);
    }
}

#[test]
fn the_default_skin_is_one_closed_manifold_of_about_2000_triangles() {
    let sim = hand_with_skin(HandModel::generic(), 2000);
    let s = skin(&sim);
    assert_closed_manifold(s, "rest");
    let n = s.triangle_count();
    assert!((1800..=2200).contains(&n), "{n} triangles");
    let volume = s.template.rest_volume();
    // A hand to the wrist is about 350–500 cm³; this one stops 45 mm up the forearm.
    assert!((200e-6..600e-6).contains(&volume), "{} cm³", volume * 1e6);
    println!(
        "{n} triangles, {} vertices, {:.1} cm³, {} follow the tissue",
        s.positions.len(),
        volume * 1e6,
        s.anchored_vertices()
    );
}

#[test]
fn a_film_skin_meets_its_budget_within_ten_percent() {
    let sim = hand_with_skin(HandModel::generic(), 20_000);
    let s = skin(&sim);
    assert_closed_manifold(s, "20k");
    let n = s.triangle_count();
    assert!((18_000..=22_000).contains(&n), "{n} triangles");
}

#[test]
fn the_skin_stays_closed_and_unbroken_through_a_fist() {
    let mut sim = hand_with_skin(HandModel::generic(), 2000);
    let rest_volume = skin_volume(skin(&sim));
    let (rest_area, _) = geometry_health(skin(&sim));
    let mut min_area = f64::INFINITY;
    for _ in 0..6 {
        run_fist(&mut sim, 10);
        let s = skin(&sim);
        let (area, finite) = geometry_health(s);
        assert!(finite, "NaN in the skin");
        min_area = min_area.min(area);
    }
    let s = skin(&sim);
    assert_closed_manifold(s, "fist");
    // No triangle collapses to nothing at a bent joint.
    assert!(min_area > 1e-3 * rest_area.max(1e-9), "{min_area} m²");
    // Bending the joints folds skin into the palm but keeps the volume near its rest value.
    let v = skin_volume(s);
    assert!(
        (v / rest_volume - 1.0).abs() < 0.15,
        "volume {} → {} cm³",
        rest_volume * 1e6,
        v * 1e6
    );
    // The fingertips are actually curled: the middle fingertip comes near the palm.
    let tip = sim
        .poses
        .iter()
        .map(|p| p.translation.x)
        .fold(f64::MIN, f64::max);
    assert!(tip < 0.16, "bones still extended: {tip}");
}

/// How far (m) a tissue node may stand outside the skin in a held fist (at rest the bound is
/// the skin offset, 1 mm). A fingertip pulp pressed on the palm bulges towards the tip; the
/// 2000-triangle skin (edges about 5 mm) follows the tissue only at its ~1000 vertices, so the
/// bulge pokes out between them: measured 2.71 mm (19 of 348 nodes out, all but one under
/// 1 mm outside the bulge), 1.55 mm since collision counts only the prisms that face a node.
/// The 20 000-triangle skin covered it to 0.12 mm; since that change the fingertips push the
/// palm pad's edge up by about 10 mm (the pad is free but for its springs) and one of its
/// nodes ends 1.62 mm outside the skin, which binds it near its rest place.
const FIST_BULGE_2K: f64 = 3e-3;
const FIST_BULGE_20K: f64 = 2e-3;

#[test]
fn every_tissue_node_is_inside_the_skin_at_rest_and_in_a_fist() {
    let mut sim = hand_with_skin(HandModel::generic(), 2000);
    let offset = SkinConfig::default().offset;
    let (nodes, outside, worst) = tissue_outside_skin(&sim);
    println!(
        "rest: {outside} of {nodes} outside, worst {:.3} mm",
        worst * 1e3
    );
    assert!(worst <= offset, "rest: {:.3} mm outside", worst * 1e3);
    run_fist(&mut sim, 60);
    let (nodes, outside, worst) = tissue_outside_skin(&sim);
    println!(
        "fist: {outside} of {nodes} outside, worst {:.3} mm",
        worst * 1e3
    );
    assert!(
        worst <= FIST_BULGE_2K,
        "fist: {:.3} mm outside",
        worst * 1e3
    );
}

#[test]
fn a_film_skin_keeps_the_pressed_tissue_inside() {
    let mut sim = hand_with_skin(HandModel::generic(), 20_000);
    run_fist(&mut sim, 60);
    let (nodes, outside, worst) = tissue_outside_skin(&sim);
    println!(
        "fist 20k: {outside} of {nodes} outside, worst {:.3} mm",
        worst * 1e3
    );
    assert!(
        worst <= FIST_BULGE_20K,
        "fist: {:.3} mm outside",
        worst * 1e3
    );
}

#[test]
fn the_skin_follows_the_tissue_where_it_is_pressed() {
    // In a fist the fingertip pulps flatten on the palm: the skin over them moves with the
    // tissue, not rigidly with the bone.
    // The rigid skin is posed on the same bones: the tissue's reaction moves them too (the
    // thumb's CMC gives way to the pressed pulps), and that is not what is measured here.
    let mut sim = hand_with_skin(HandModel::generic(), 2000);
    run_fist(&mut sim, 60);
    let mut rigid = skin(&sim).clone();
    rigid.update(&sim.poses, None);
    let (a, b) = (skin(&sim), &rigid);
    let mut moved: Vec<f32> = a
        .positions
        .iter()
        .zip(&b.positions)
        .map(|(p, q)| Vec3::from_array(*p).distance(Vec3::from_array(*q)))
        .collect();
    moved.sort_by(f32::total_cmp);
    let (median, max) = (moved[moved.len() / 2], moved[moved.len() - 1]);
    println!("skin over tissue vs rigid: median {median} m, max {max} m");
    assert!(
        max > 0.2e-3,
        "tissue deformation shows in the skin: {max} m"
    );
    assert!(
        median < 0.05e-3,
        "but only where the tissue is: median {median} m"
    );
}

#[test]
fn a_left_hand_skin_is_the_mirror_image() {
    let right = hand_with_skin(HandModel::generic(), 2000);
    let mut model = HandModel::generic();
    model.side = Side::Left;
    let left = hand_with_skin(model, 2000);
    assert_closed_manifold(skin(&left), "left");
    let (r, l) = (skin(&right), skin(&left));
    assert_eq!(r.positions.len(), l.positions.len());
    for (p, q) in r.positions.iter().zip(&l.positions) {
        assert!((p[0] - q[0]).abs() < 1e-6 && (p[1] - q[1]).abs() < 1e-6);
        assert!((p[2] + q[2]).abs() < 1e-6);
    }
    assert!(skin_volume(l) > 0.0, "outward winding after mirroring");
}

#[test]
fn bad_skin_settings_are_rejected_naming_the_field() {
    let sim = HandSimulation::new(HandModel::generic(), None);
    let e = sim
        .with_skin(&SkinConfig {
            triangles: 10,
            ..Default::default()
        })
        .err()
        .unwrap();
    assert_eq!(e, SkinError::Triangles(10));
    assert!(e.to_string().contains("skin.triangles = 10"));
    for bad in [f64::NAN, -1e-3, 1.0] {
        let e = SkinConfig {
            offset: bad,
            ..Default::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("skin.offset"), "{e}");
    }
}

#[test]
fn buffers_keep_their_capacity_from_step_to_step() {
    let mut sim = hand_with_skin(HandModel::generic(), 2000);
    let caps = |s: &SkinSurface| (s.positions.capacity(), s.normals.capacity());
    let before = caps(skin(&sim));
    run_fist(&mut sim, 20);
    assert_eq!(caps(skin(&sim)), before);
}

#[test]
fn a_scaled_hand_gets_a_palm_pad_and_a_skin_of_its_size() {
    // A child's hand: 0.75 of the generic length and breadth.
    let generic = HandModel::generic();
    let s = 0.75;
    let child = generic
        .scaled(s * generic.hand_length(), s * generic.hand_breadth())
        .unwrap();
    let palm = |model: &HandModel| {
        let layout = bevy_hand::skeleton::bone_layout(model);
        let shapes = bevy_hand::tissue::tissue_shapes(model, &layout, &TissueConfig::default());
        shapes.last().unwrap().spec
    };
    let (big, small) = (palm(&generic), palm(&child));
    assert!((small.centre - big.centre * s).length() < 1e-12);
    assert!((small.radii - big.radii * s).length() < 1e-12);
    // The skin encloses about s³ of the generic volume, and the scaled hand's tissue.
    let adult = hand_with_skin(generic, 2000);
    let sim = hand_with_skin(child, 2000);
    let ratio = skin(&sim).template.rest_volume() / skin(&adult).template.rest_volume();
    assert!(
        (ratio / (s * s * s) - 1.0).abs() < 0.1,
        "volume ratio {ratio:.3}, expected about {:.3}",
        s * s * s
    );
    let (total, outside, worst) = tissue_outside_skin(&sim);
    assert!(
        worst <= SkinConfig::default().offset,
        "{outside} of {total} tissue nodes outside the skin, by up to {:.3} mm",
        worst * 1e3
    );
}

/// The skin's polygonisation grid is bounded: a model thirty times a hand's size, handed to the
/// skin builder directly (the model's own size check would reject it first), is a named error,
/// not an allocation of gigabytes.
#[test]
fn a_model_too_large_for_the_skin_grid_is_an_error() {
    let mut model = HandModel::generic();
    for digit in &mut model.digits {
        digit.metacarpal.base = digit.metacarpal.base.map(|c| 30.0 * c);
        digit.metacarpal.length *= 30.0;
        digit.metacarpal.radius *= 30.0;
        for p in &mut digit.phalanges {
            p.length *= 30.0;
            p.radius *= 30.0;
        }
    }
    assert!(model.validate().is_err());
    let e = bevy_hand::skin::SkinTemplate::build(&model, &SkinConfig::default())
        .err()
        .unwrap();
    assert!(matches!(e, SkinError::GridTooLarge { .. }), "{e}");
    assert!(e.to_string().contains("skin.triangles"), "{e}");
}
