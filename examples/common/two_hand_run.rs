//! The runner's two-hand scenarios: a scenario with a `second_hand` runs as a
//! [`HandWorld`], the first hand's frame the world's, each hand driven by its own keyframes,
//! its objects moved along their paths in the world and each hand skinned if the settings say
//! so; the summary gives the step's cost, the bounds over both hands' tissue, how many nodes of
//! one hand rest on the other, and the largest load on an object.

use std::time::Instant;

use bevy_hand::anatomy::HandModel;
use bevy_hand::simulation::HandWorld;
use bevy_hand::skeleton::BonePose;
use bevy_hand::skin::SkinConfig;

use super::scenario::{Scenario, SecondHand};
use super::{Flags, StageSeries, angles_json, apply_keyframes, fail, limit_violation};
use super::{step_options, timeline, tissue_config};

/// Runs a two-hand scenario: `model` is the first hand's (scaled, sided), `second` the
/// other's place and keyframes. Prints the JSON summary line and returns it.
pub fn run(
    path: &str,
    scenario: &Scenario,
    second: &SecondHand,
    model: HandModel,
    csv_path: Option<&str>,
    flags: &Flags,
) -> serde_json::Value {
    let s = &scenario.settings;
    if !s.tissue {
        fail(format!(
            "{path}: settings.tissue = false: the hands of a scenario with a second_hand touch \
             through their tissue"
        ));
    }
    if csv_path.is_some() {
        fail(format!(
            "{path}: --csv writes one hand's steps; a scenario with a second_hand has two"
        ));
    }
    let root = second
        .root()
        .unwrap_or_else(|e| fail(format!("{path}: {e}")));
    let other = model.clone().with_side(second.side);
    let keyframes = [
        timeline(
            &scenario.keyframes,
            scenario.random.as_ref(),
            &model,
            scenario.duration,
        ),
        timeline(
            &second.keyframes,
            second.random.as_ref(),
            &other,
            scenario.duration,
        ),
    ]
    .map(|k| k.unwrap_or_else(|e| fail(format!("{path}: {e}"))));
    let tissue = tissue_config(s, flags);
    let mut world = HandWorld::new(&[(model, BonePose::default()), (other, root)], &tissue)
        .unwrap_or_else(|e| fail(format!("{path}: {e}")));
    for hand in &mut world.hands {
        hand.options.reaction = flags.reaction.unwrap_or(s.reaction);
    }
    for (i, spec) in scenario.objects.iter().enumerate() {
        let object = spec
            .object(i)
            .unwrap_or_else(|e| fail(format!("{path}: {e}")));
        world.add_object(object);
    }
    if s.skin {
        let skin = SkinConfig {
            triangles: s.skin_triangles,
            ..Default::default()
        };
        for hand in 0..world.hands.len() {
            world
                .set_skin(hand, Some(&skin))
                .unwrap_or_else(|e| fail(format!("{path}: settings: {e}")));
        }
    }
    let options = step_options(s, flags);
    let steps = (scenario.duration / scenario.dt).round() as usize;
    let mut next = [0, 0];
    let mut times = StageSeries::default();
    let (mut max_collision_substeps, mut max_integration_substeps) = (0u32, 0u32);
    let (mut max_cg, mut solves, mut cg_total) = (0u32, 0u64, 0u64);
    let (mut max_pen, mut max_vol, mut max_violation): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let (mut max_force, mut max_kkt): (f64, f64) = (0.0, 0.0);
    let mut most_across = 0;
    let mut max_object_force: f64 = 0.0;
    let mut nan = false;
    for step in 0..steps {
        let time = step as f64 * scenario.dt;
        for (hand, field) in [(0, "keyframes"), (1, "second_hand.keyframes")] {
            let sim = &mut world.hands[hand];
            apply_keyframes(sim, &keyframes[hand], &mut next[hand], time, path, field);
        }
        for (k, spec) in scenario.objects.iter().enumerate() {
            // Where the object is at the end of this step.
            world
                .move_object(k, spec.pose(time + scenario.dt))
                .unwrap_or_else(|e| fail(format!("{path}: objects[{k}]: {e}")));
        }
        let start = Instant::now();
        let stats = world.step(scenario.dt, &options);
        let total = start.elapsed().as_secs_f64() * 1e6;
        times.total.push(total);
        times.equilibrium.push(
            world
                .hands
                .iter()
                .map(|h| h.report.timings.drive_us + h.report.timings.equilibrium_us)
                .sum(),
        );
        times.collision.push(stats.collision_us);
        times.deformation.push(stats.deformation_us);
        times
            .skin
            .push(world.hands.iter().map(|h| h.report.timings.skin_us).sum());
        times.objects.push(stats.objects_us);
        max_collision_substeps = max_collision_substeps.max(stats.collision_substeps);
        max_integration_substeps = max_integration_substeps.max(stats.integration_substeps);
        max_cg = max_cg.max(stats.solver_iterations);
        solves += stats.solves as u64;
        cg_total += stats.solver_iterations_total;
        max_pen = max_pen.max(stats.max_penetration_after);
        max_vol = max_vol.max(stats.max_volume_error);
        max_force = max_force.max(stats.max_contact_force);
        most_across = most_across.max(across(&world));
        for o in world.object_loads() {
            max_object_force = max_object_force.max(o.force.length());
            if std::env::var("DBG").is_ok() {
                eprintln!(
                    "step {step} F {:.3} bone {:.3} contacts {}",
                    o.force.length(),
                    o.bone_force.length(),
                    o.contacts
                );
            }
        }
        for (hand, solution) in world.hands.iter().zip(&world.solutions) {
            let (violation, bad_angle) = limit_violation(&hand.model, &hand.angles);
            max_violation = max_violation.max(violation);
            nan |= bad_angle;
            max_kkt = max_kkt.max(solution.kkt_residual);
        }
        nan |= world
            .tissue
            .parts
            .iter()
            .any(|p| p.mesh.positions.iter().any(|x| !x.is_finite()));
    }
    let mut summary = serde_json::json!({
        "scenario": path,
        "hands": world.hands.len(),
        "nodes": world.tissue.node_count(),
        "springs": world.tissue.spring_count(),
        "skin_triangles": world.skin(0).map_or(0, |k| k.triangle_count()),
        "objects": scenario.objects.len(),
        "max_object_force_n": max_object_force,
        "steps": steps,
        "dt_s": scenario.dt,
        "integrator": s.integrator.name(),
        "schedule": format!("{:?}", options.schedule),
        "contact_model": format!("{:?}", options.contact_model),
        "collision_substeps": max_collision_substeps,
        "integration_substeps": max_integration_substeps,
        "solves_per_step_mean": solves as f64 / steps.max(1) as f64,
        "cg_iterations_mean": cg_total as f64 / solves.max(1) as f64,
        "cg_iterations_max": max_cg,
        "max_penetration_mm": max_pen * 1e3,
        "max_mesh_contact_force_n": max_force,
        "max_volume_error": max_vol,
        // Surface nodes of either hand resting on the other: the hands touch while it is above 0.
        "max_nodes_across": most_across,
        "final_nodes_across": across(&world),
        "max_kkt_residual_nm": max_kkt,
        "max_limit_violation_rad": max_violation.max(0.0),
        "nan_detected": nan,
        "final_angles_deg": [
            angles_json(&world.hands[0].model, &world.hands[0].angles),
            angles_json(&world.hands[1].model, &world.hands[1].angles),
        ],
    });
    if let Some(fields) = summary.as_object_mut() {
        fields.extend(times.summary(steps, scenario.dt));
    }
    println!("{summary}");
    summary
}

/// Surface nodes of either hand resting on the other.
fn across(world: &HandWorld) -> usize {
    world.contacts_between(0, 1) + world.contacts_between(1, 0)
}
