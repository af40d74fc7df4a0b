//! Convergence in contact as the step shrinks: the index pad pressed by a frictionless rigid
//! plane, the pad's inner shell on the bone and no volume projection (the configuration in
//! which the step decides nothing by position: README, "Convergence in contact"), converges at
//! implicit Euler's first order against a run at a 64× smaller step.

#[path = "../examples/common/plane_press.rs"]
mod plane_press;

use plane_press::{PlanePress, SAMPLE, error, run};

#[test]
fn a_pad_pressed_by_a_frictionless_plane_converges_at_first_order_as_the_step_halves() {
    let press = PlanePress {
        volume_passes: 0,
        friction: Some(0.0),
        inner_shell_attached: true,
        ..Default::default()
    };
    let (reference, _) = run(SAMPLE / 128.0, &press);
    let errors: Vec<f64> = [2.0, 4.0, 8.0, 16.0]
        .iter()
        .map(|&d| error(&run(SAMPLE / d, &press).0, &reference).0)
        .collect();
    println!("RMS pad node error (mm) at δ = 5, 2.5, 1.25, 0.625 ms: {errors:?}");
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        // First order halves the error; 0.58 allows for the contact set's discrete changes.
        assert!(
            order > 0.58 && order < 1.6,
            "observed order {order:.2} between {:.3e} and {:.3e} mm",
            pair[0],
            pair[1]
        );
    }
    let mean = (errors[0] / errors[3]).log2() / 3.0;
    assert!(mean > 0.8 && mean < 1.3, "mean observed order {mean:.2}");
}
