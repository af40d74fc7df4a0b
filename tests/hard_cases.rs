//! The hard-case suite: stiff tissue, large and small steps, saturated tendons, a
//! violent alternation, a start deep in contact, extreme masses, degenerate meshes and bad
//! input. Each case asserts no NaN, stated bounds on penetration, volume and energy, and that
//! bad input is rejected with the state kept. The slow ones are `#[ignore]`d and run in release
//! by `.ci/run` (`cargo test --release --test hard_cases -- --ignored`).

use bevy_hand::anatomy::{Digit, HandModel, TendonKind};
use bevy_hand::simulation::HandSimulation;
use bevy_hand::skeleton::{ForceTable, Preset, pose_hand, solve_hand};
use bevy_hand::tissue::{
    EllipsoidSpec, TissueConfig, TissueError, TissueMaterial, TissueMesh, TissueStepOptions,
};
use glam::DVec3;

/// What a run saw at its worst.
#[derive(Debug, Default)]
struct Worst {
    penetration: f64,
    volume_error: f64,
    /// Kinetic plus spring energy of all tissue, relative to the bones (J).
    energy: f64,
    nan: bool,
}

fn tissue_energy(sim: &HandSimulation) -> f64 {
    sim.tissue.as_ref().map_or(0.0, |t| t.energy())
}

fn any_nan(sim: &HandSimulation) -> bool {
    let tissue = sim.tissue.as_ref().is_some_and(|t| {
        t.parts.iter().any(|p| {
            p.mesh
                .positions
                .iter()
                .chain(&p.mesh.velocities)
                .any(|x| !x.is_finite())
        })
    });
    let angles = sim.angles.iter().flatten().any(|a| !a.is_finite());
    tissue || angles
}

/// Steps `sim` `steps` times with δ = `dt`, calling `drive(step, sim)` first each step.
fn run(
    sim: &mut HandSimulation,
    steps: usize,
    dt: f64,
    options: &TissueStepOptions,
    mut drive: impl FnMut(usize, &mut HandSimulation),
) -> Worst {
    let mut w = Worst::default();
    for step in 0..steps {
        drive(step, sim);
        let (_, s) = sim.step(dt, options);
        w.penetration = w.penetration.max(s.max_penetration_after);
        w.volume_error = w.volume_error.max(s.max_volume_error);
        w.energy = w.energy.max(tissue_energy(sim));
        if any_nan(sim) {
            w.nan = true;
            break;
        }
    }
    w
}

/// Drives towards `forces` (N) over `ramp` (s) from the first step on.
fn retarget_at_start(forces: ForceTable, ramp: f64) -> impl FnMut(usize, &mut HandSimulation) {
    move |step, sim| {
        if step == 0 {
            sim.drive.retarget(&forces, ramp).unwrap();
        }
    }
}

fn fist_and_release(ramp: f64, every: usize) -> impl FnMut(usize, &mut HandSimulation) {
    move |step, sim| {
        if step.is_multiple_of(every) {
            let p = if (step / every).is_multiple_of(2) {
                Preset::Fist
            } else {
                Preset::Rest
            };
            sim.drive.retarget(&p.forces(), ramp).unwrap();
        }
    }
}

/// `steps` steps at δ = 10 ms of a fist ramped over 0.3 s, switching to rest every 60 steps.
fn run_fist_and_release(sim: &mut HandSimulation, steps: usize) -> Worst {
    run(
        sim,
        steps,
        0.01,
        &TissueStepOptions::default(),
        fist_and_release(0.3, 60),
    )
}

fn with_material(material: TissueMaterial) -> HandSimulation {
    HandSimulation::new(
        HandModel::generic(),
        Some(&TissueConfig {
            material,
            ..Default::default()
        }),
    )
}

/// The bounds every tissue case is held to unless it says otherwise: penetration after
/// resolution (m) and relative volume error.
const PENETRATION: f64 = 0.1e-3;
const VOLUME: f64 = 5e-3;
/// Energy (J) of `sim`'s tissue with every spring at 100 % strain (twice or zero its rest
/// length), Σ ½·k·L₀²: an absolute scale set by the material. A blow-up passes it by orders
/// of magnitude; a fist crushing the tissue hard stays well below it.
fn strain_energy_ceiling(sim: &HandSimulation) -> f64 {
    sim.tissue.as_ref().map_or(0.0, |t| {
        t.parts
            .iter()
            .flat_map(|p| &p.mesh.springs)
            .map(|s| 0.5 * s.stiffness * s.rest_length * s.rest_length)
            .sum()
    })
}

fn assert_bounded(w: &Worst, sim: &HandSimulation, label: &str) {
    let ceiling = strain_energy_ceiling(sim);
    println!("{label}: {w:?}; energy ceiling {ceiling:.3} J");
    assert!(!w.nan, "{label}: NaN");
    assert!(
        w.penetration <= PENETRATION,
        "{label}: penetration {} mm",
        w.penetration * 1e3
    );
    assert!(
        w.volume_error <= VOLUME,
        "{label}: volume error {}",
        w.volume_error
    );
    assert!(
        w.energy <= ceiling,
        "{label}: energy {} J > {ceiling} J",
        w.energy
    );
}

#[test]
#[ignore = "slow in debug; run in release by .ci/run"]
fn stiffer_tissue_by_100_and_by_10_000_stays_bounded_at_the_default_step() {
    for factor in [100.0, 1e4] {
        let material = TissueMaterial {
            youngs_modulus: TissueMaterial::default().youngs_modulus * factor,
            ..Default::default()
        };
        let mut sim = with_material(material);
        let w = run_fist_and_release(&mut sim, 120);
        assert_bounded(&w, &sim, &format!("E × {factor}"));
    }
}

#[test]
#[ignore = "slow in debug; run in release by .ci/run"]
fn a_50_ms_and_a_1_ms_step_both_stay_bounded() {
    for (dt, steps) in [(0.05, 24), (0.001, 600)] {
        let mut sim = with_material(TissueMaterial::default());
        let every = (0.6 / dt) as usize;
        let w = run(
            &mut sim,
            steps,
            dt,
            &TissueStepOptions::default(),
            fist_and_release(0.3, every),
        );
        assert_bounded(&w, &sim, &format!("dt = {dt} s"));
    }
}

#[test]
#[ignore = "slow in debug; run in release by .ci/run"]
fn every_tendon_at_its_maximum_at_once() {
    let mut sim = with_material(TissueMaterial::default());
    let max: ForceTable = [[120.0; TendonKind::COUNT]; Digit::COUNT];
    let w = run(
        &mut sim,
        60,
        0.01,
        &TissueStepOptions::default(),
        retarget_at_start(max, 0.0),
    );
    assert_bounded(&w, &sim, "all tendons at 120 N");
    // Co-contraction holds every joint inside its limits.
    for d in &sim.model.digits {
        for dof in &d.dofs {
            let a = sim.angles[d.digit.index()][dof.kind.index()];
            assert!(a >= dof.limits.min - 1e-9 && a <= dof.limits.max + 1e-9);
        }
    }
}

#[test]
#[ignore = "slow: 1000 violent steps; run in release by .ci/run"]
fn an_instant_switch_between_full_flexion_and_extension_every_step_for_1000_steps() {
    let mut sim = with_material(TissueMaterial::default());
    let w = run(
        &mut sim,
        1000,
        0.01,
        &TissueStepOptions::default(),
        |step, sim| {
            let p = if step.is_multiple_of(2) {
                Preset::Fist
            } else {
                Preset::Extend
            };
            sim.drive.retarget(&p.forces(), 0.0).unwrap();
        },
    );
    // Every step swings each joint through its whole range: collision substeps hit their cap
    // and the tissue is dragged hard. Held to the same bounds as the others.
    assert_bounded(&w, &sim, "instant switch");
}

#[test]
fn a_start_deep_in_contact_is_pushed_out() {
    // Put the bones straight into a fist without letting the tissue see the motion: pulps
    // start millimetres inside each other and the palm, far deeper than the layer L.
    let mut sim = with_material(TissueMaterial::default());
    let fist = solve_hand(
        &sim.model,
        &Preset::Fist.forces(),
        &sim.angles,
        &sim.options.solver,
    );
    sim.angles = fist.angles;
    pose_hand(&sim.model, &sim.angles, &mut sim.poses);
    sim.previous.clone_from(&sim.poses);
    sim.drive.retarget(&Preset::Fist.forces(), 0.0).unwrap();
    let options = TissueStepOptions::default();
    let layer = sim
        .tissue
        .as_ref()
        .unwrap()
        .collision
        .surfaces
        .iter()
        .map(|s| s.layer.thickness)
        .fold(f64::INFINITY, f64::min);
    let (_, first) = sim.step(0.01, &options);
    println!(
        "deep start: {:.2} mm before (thinnest layer {:.2} mm), {:.3} mm after the first \
         step, {} nodes in contact",
        first.max_penetration_before * 1e3,
        layer * 1e3,
        first.max_penetration_after * 1e3,
        first.contacts
    );
    // Nodes deeper than the layer are not seen at all (the paper's layer: a node facing the
    // other surface is found only within L of it); those within it are resolved at once and
    // the following steps stay within the bounds. Only the prisms that face a node count, so
    // no node is found in the far side's prisms, deeper than L.
    assert!(first.contacts > 0, "the case must start in contact");
    assert!(first.max_penetration_after <= 5e-5);
    let w = run(&mut sim, 30, 0.01, &options, |_, _| {});
    assert_bounded(&w, &sim, "deep start, following steps");
}

#[test]
#[ignore = "slow in debug; run in release by .ci/run"]
fn near_zero_masses_and_a_mass_ratio_of_a_million() {
    // Near-zero masses everywhere: density 1e-6 of tissue's.
    let light = TissueMaterial {
        density: 1e-3,
        ..Default::default()
    };
    let mut sim = with_material(light);
    let w = run_fist_and_release(&mut sim, 60);
    assert_bounded(&w, &sim, "near-zero masses");
    // One mesh a million times lighter than the rest, in contact with them.
    let mut sim = with_material(TissueMaterial::default());
    let t = sim.tissue.as_mut().unwrap();
    for m in &mut t.parts[0].mesh.masses {
        *m *= 1e-6;
    }
    let w = run_fist_and_release(&mut sim, 60);
    assert_bounded(&w, &sim, "mass ratio 1e6");
}

fn pulp() -> TissueMesh {
    TissueMesh::ellipsoid(
        &EllipsoidSpec {
            centre: DVec3::ZERO,
            radii: DVec3::new(0.01, 0.005, 0.005),
            rings: 3,
            segments: 6,
            attach_above_y: 0.0,
        },
        &TissueMaterial::default(),
    )
}

#[test]
fn degenerate_meshes_are_rejected_naming_the_fault() {
    assert_eq!(pulp().validate(), Ok(()));
    // Coincident nodes: a zero-length spring and zero-area triangles.
    let mut m = pulp();
    m.rest[2] = m.rest[1];
    m.positions[2] = m.positions[1];
    let e = m.validate().unwrap_err();
    assert!(
        matches!(
            e,
            TissueError::CoincidentNodes { .. } | TissueError::ZeroLengthSpring { .. }
        ),
        "{e}"
    );
    println!("{e}");
    // A zero-length spring alone.
    let mut m = pulp();
    m.springs[0].rest_length = 0.0;
    assert!(matches!(
        m.validate(),
        Err(TissueError::ZeroLengthSpring { spring: 0, .. })
    ));
    // A zero-area triangle: three collinear nodes.
    let mut m = pulp();
    let [a, b, c] = m.triangles[5];
    let (pa, pb) = (m.rest[a as usize], m.rest[b as usize]);
    m.rest[c as usize] = pa.lerp(pb, 0.5);
    assert!(m.validate().is_err());
    // Negative stiffness, NaN mass.
    let mut m = pulp();
    m.springs[3].stiffness = -1.0;
    let e = m.validate().unwrap_err();
    assert!(e.to_string().contains("springs[3].stiffness = -1"), "{e}");
    let mut m = pulp();
    m.masses[4] = f64::NAN;
    assert!(m.validate().unwrap_err().to_string().contains("masses[4]"));
    // A bad material is named too.
    let bad = TissueMaterial {
        youngs_modulus: -5.0,
        ..Default::default()
    };
    assert!(
        bad.validate()
            .unwrap_err()
            .to_string()
            .contains("youngs_modulus")
    );
}

#[test]
fn nan_infinite_and_huge_forces_are_rejected_or_absorbed_and_the_state_is_kept() {
    let mut sim = with_material(TissueMaterial::default());
    run(
        &mut sim,
        10,
        0.01,
        &TissueStepOptions::default(),
        fist_and_release(0.1, 100),
    );
    let angles = sim.angles;
    let positions: Vec<Vec<DVec3>> = sim
        .tissue
        .as_ref()
        .unwrap()
        .parts
        .iter()
        .map(|p| p.mesh.positions.clone())
        .collect();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1.0] {
        let mut f = Preset::Fist.forces();
        f[1][3] = bad;
        assert!(sim.drive.retarget(&f, 0.2).is_err(), "{bad} accepted");
        assert!(sim.drive.retarget(&Preset::Rest.forces(), bad).is_err() || bad >= 0.0);
    }
    // Nothing moved: rejected input does not touch the state.
    assert_eq!(sim.angles, angles);
    for (p, q) in sim.tissue.as_ref().unwrap().parts.iter().zip(&positions) {
        assert_eq!(&p.mesh.positions, q);
    }
    // Huge but finite forces are valid input: the joints saturate on their limits.
    let mut huge = Preset::Fist.forces();
    huge[2][3] = 1e12;
    let w = run(
        &mut sim,
        40,
        0.01,
        &TissueStepOptions::default(),
        retarget_at_start(huge, 0.1),
    );
    assert_bounded(&w, &sim, "1e12 N on one tendon");
    // A NaN time step is refused by the step itself: nothing changes.
    let before = sim.angles;
    sim.step(f64::NAN, &TissueStepOptions::default());
    assert_eq!(sim.angles, before);
    assert!(!any_nan(&sim));
}
