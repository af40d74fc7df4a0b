//! Ramps into a fist over 0.3 s and holds it, printing every 0.1 s the penetration after
//! resolution, the volume error, the contacts, the fastest free tissue node (relative to its
//! bone) and the tissue energy: it shows whether a held fist comes to rest (it does since
//! contacts persist between steps; before, contact chatter kept nodes at 0.3–1.2 m/s).
//!
//! ```sh
//! cargo run --release --example fist_hold -- 0.01   # δ in s (default 0.01)
//! ```

use bevy_hand::anatomy::HandModel;
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::Preset;
use bevy_hand::tissue::{TissueConfig, TissueStepOptions};

fn main() {
    let dt: f64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.01);
    let mut sim = HandSimulation::new(HandModel::generic(), Some(&TissueConfig::default()));
    sim.drive.retarget(&Preset::Fist.forces(), 0.3).unwrap();
    let steps = (0.8 / dt).round() as usize;
    let every = ((0.1 / dt).round() as usize).max(1);
    let (mut penetration, mut volume): (f64, f64) = (0.0, 0.0);
    println!("δ = {dt} s");
    for step in 0..steps {
        let (_, s) = sim.step(dt, &TissueStepOptions::default());
        penetration = penetration.max(s.max_penetration_after);
        volume = volume.max(s.max_volume_error);
        if (step + 1) % every == 0 {
            let t = sim.tissue.as_ref().unwrap();
            let fastest = t
                .parts
                .iter()
                .flat_map(|p| {
                    p.mesh
                        .velocities
                        .iter()
                        .zip(&p.mesh.attached)
                        .filter(|(_, a)| !**a)
                        .map(|(v, _)| v.length())
                })
                .fold(0.0, f64::max);
            println!(
                "t = {:.2} s: max penetration after so far {:.3} mm, max volume error so far {:.1e}, \
                 contacts {}, fastest free node {:.2} m/s, energy {:.3} J, collision substeps {}",
                (step + 1) as f64 * dt,
                penetration * 1e3,
                volume,
                s.contacts,
                fastest,
                t.energy(),
                s.collision_substeps
            );
        }
    }
}
