//! What a free soft ball on the palm costs: a 40 mm ball dropped 1 cm onto the palm-up hand
//! under its weight, which rolls to the heel of the hand and rests on the bones and the
//! tissue (`tissue::bone_obstacles`), stepped at 10 ms for 2 s. Per phase: the whole step's
//! wall time (mean, p95, max, median) and real-time factor, and of it the objects stage
//! (where the free body is tested against the bones' capsules; this scene has no scene
//! object), with the ball's penetration and volume error.
//!
//! ```sh
//! cargo run --release --example soft_ball_palm
//! ```

use bevy_platform::time::Instant;
use glam::DVec3;

use bevy_hand::anatomy::HandModel;
use bevy_hand::simulation::HandSimulation;
use bevy_hand::tissue::{SoftBodySpec, TissueConfig, TissueStepOptions};

const DT: f64 = 0.01;

/// Mean, p95, max and median of `v` (µs).
fn summary(v: &mut [f64]) -> (f64, f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
    (mean, at(0.95), at(1.0), at(0.5))
}

fn main() {
    let mut sim = HandSimulation::new(HandModel::generic(), Some(&TissueConfig::default()));
    let ball = sim
        .tissue
        .as_mut()
        .expect("tissue")
        .add_soft_body(&SoftBodySpec {
            centre: DVec3::new(0.05, -0.05, 0.0),
            radius: 0.02,
            ..Default::default()
        })
        .expect("a valid ball");
    // Palm up: the hand frame's +Y is up.
    sim.options.free_body_gravity = Some(DVec3::Y * 9.81);
    let rest_volume = sim.tissue.as_ref().unwrap().parts[ball].mesh.rest_volume;
    let options = TissueStepOptions::default();
    println!(
        "phase              steps  step µs: mean    p95     max  median  real-time  objects µs: mean    p95     max  penetration mm  volume error"
    );
    for (phase, steps) in [
        ("falling 0-0.3 s", 30),
        ("landing 0.3-1 s", 70),
        ("resting 1-2 s", 100),
    ] {
        let (mut step_us, mut objects_us) = (Vec::new(), Vec::new());
        let (mut penetration, mut volume): (f64, f64) = (0.0, 0.0);
        for _ in 0..steps {
            let start = Instant::now();
            let (_, stats) = sim.step(DT, &options);
            step_us.push(start.elapsed().as_secs_f64() * 1e6);
            objects_us.push(stats.objects_us);
            penetration = penetration.max(stats.max_penetration_after);
            let mesh = &sim.tissue.as_ref().unwrap().parts[ball].mesh;
            volume = volume.max((mesh.volume() / rest_volume - 1.0).abs());
        }
        let (mean, p95, max, median) = summary(&mut step_us);
        let (o_mean, o_p95, o_max, _) = summary(&mut objects_us);
        println!(
            "{phase:17}  {steps:5}  {mean:13.0}  {p95:5.0}  {max:6.0}  {median:6.0}  {:9.1}  {o_mean:16.0}  {o_p95:5.0}  {o_max:6.0}  {:14.4}  {volume:.1e}",
            DT * 1e6 / mean,
            penetration * 1e3
        );
    }
    let centre = sim.tissue.as_ref().unwrap().part_centre(ball).unwrap();
    println!("# the ball rests at {:.1?} mm (hand frame)", centre * 1e3);
}
