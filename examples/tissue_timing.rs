//! Per-stage cost of the soft-tissue step in a fist, for each integrator, at the default
//! resolution: a ramp into a fist (0.3 s), then holding it (0.5 s).
//!
//! ```sh
//! cargo run --release --example tissue_timing
//! ```

use bevy_hand::anatomy::HandModel;
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::Preset;
use bevy_hand::tissue::{Integrator, TissueConfig, TissueStepOptions};

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let model = HandModel::generic();
    println!(
        "integrator                  phase  collision µs  deformation µs  substeps (collision × integration)  contacts  max penetration after (mm)  max volume error"
    );
    for integrator in Integrator::ALL {
        let mut sim = HandSimulation::new(model.clone(), Some(&TissueConfig::default()));
        if integrator == Integrator::ALL[0] {
            let tissue = sim.tissue.as_ref().expect("tissue");
            println!(
                "# {} nodes, {} springs, {} meshes",
                tissue.node_count(),
                tissue.spring_count(),
                tissue.parts.len()
            );
        }
        let options = TissueStepOptions {
            integrator,
            ..Default::default()
        };
        sim.drive.retarget(&Preset::Fist.forces(), 0.3).unwrap();
        for (phase, steps) in [("ramp", 30), ("hold", 50)] {
            let (mut col, mut def) = (Vec::new(), Vec::new());
            let (mut sub_c, mut sub_i, mut contacts) = (0, 0, 0);
            let (mut pen, mut vol): (f64, f64) = (0.0, 0.0);
            for _ in 0..steps {
                let (_, s) = sim.step(0.01, &options);
                col.push(s.collision_us);
                def.push(s.deformation_us);
                sub_c = sub_c.max(s.collision_substeps);
                sub_i = sub_i.max(s.integration_substeps);
                contacts = contacts.max(s.contacts);
                pen = pen.max(s.max_penetration_after);
                vol = vol.max(s.max_volume_error);
            }
            println!(
                "{:26}  {phase:5}  {:12.0}  {:14.0}  {:>9} × {:<24}  {contacts:8}  {:26.4}  {vol:.1e}",
                integrator.name(),
                median(&mut col),
                median(&mut def),
                sub_c,
                sub_i,
                pen * 1e3
            );
        }
    }
}
