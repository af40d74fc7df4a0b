//! Long-run stability of the tissue. `#[ignore]`d as slow; `.ci/run` runs it in release:
//! `cargo test --release --test stability -- --ignored`.

use bevy_hand::anatomy::HandModel;
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::Preset;
use bevy_hand::tissue::{Integrator, TissueConfig, TissueStepOptions};

fn run(steps: usize, switch_every: usize, ramp: f64, integrator: Integrator) -> (f64, f64, f64) {
    let mut sim = HandSimulation::new(HandModel::generic(), Some(&TissueConfig::default()));
    let rest: Vec<_> = sim
        .tissue
        .as_ref()
        .unwrap()
        .parts
        .iter()
        .map(|p| p.mesh.rest.clone())
        .collect();
    let options = TissueStepOptions {
        integrator,
        ..Default::default()
    };
    let (mut max_disp, mut max_pen, mut max_vol): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for step in 0..steps {
        if step.is_multiple_of(switch_every) {
            let target = if (step / switch_every).is_multiple_of(2) {
                Preset::Fist
            } else {
                Preset::Extend
            };
            sim.drive.retarget(&target.forces(), ramp).unwrap();
        }
        let (_, s) = sim.step(0.01, &options);
        max_pen = max_pen.max(s.max_penetration_after);
        max_vol = max_vol.max(s.max_volume_error);
        for (part, rest) in sim.tissue.as_ref().unwrap().parts.iter().zip(&rest) {
            for (p, r) in part.mesh.positions.iter().zip(rest) {
                assert!(p.is_finite(), "NaN at step {step}");
                max_disp = max_disp.max(p.distance(*r));
            }
        }
    }
    (max_disp, max_pen, max_vol)
}

#[test]
#[ignore = "slow: 10^4 steps; run in release by .ci/run"]
fn ten_thousand_steps_of_fist_and_release_stay_finite_and_bounded() {
    let (disp, pen, vol) = run(10_000, 50, 0.2, Integrator::default());
    println!(
        "max displacement {:.3} mm, max penetration after {:.4} mm, max volume error {vol:.2e}",
        disp * 1e3,
        pen * 1e3
    );
    assert!(
        disp < 0.05,
        "a node moved {disp} m from rest in its bone frame"
    );
    assert!(pen <= 0.05e-3, "penetration after resolution {pen} m");
    assert!(vol <= 1e-3, "volume error {vol}");
}
