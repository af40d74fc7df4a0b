//! Convergence in contact as the step δ shrinks: the index pad pressed by a rigid plane
//! rising at a constant speed (the press of `examples/press.rs`, faster and shorter), run at
//! δ = 10 ms, 5 ms, … and compared with a run at a far smaller step (the reference). Every
//! 10 ms the pad's nodes (hand frame) are compared; the table gives the RMS and largest node
//! error (mm) of each δ and the observed order log₂(e(2δ)/e(δ)). A first-order integrator
//! converging should show errors halving (order ≈ 1) once δ is small enough.
//!
//! ```sh
//! cargo run --release --example contact_convergence -- [--volume-passes 3] [--friction 0.8] \
//!     [--inner-shell-attached] [--bulk-modulus 0] [--reference 512] [--halvings 8] [--speed 0.01]
//! ```
//!
//! The flags switch off, one at a time, the parts of the step that decide by position rather
//! than by time: the volume projection (`--volume-passes 0`), friction (`--friction 0`), the
//! free inner shell (`--inner-shell-attached`). The README gives what each does to the order.

#[path = "common/plane_press.rs"]
mod plane_press;

use plane_press::{DURATION, PlanePress, SAMPLE, error, run};

fn fail(message: String) -> ! {
    eprintln!("contact_convergence: {message}");
    std::process::exit(2);
}

struct Settings {
    press: PlanePress,
    /// The reference's step is SAMPLE / reference.
    reference: u32,
    halvings: u32,
}

fn parse() -> Settings {
    let mut s = Settings {
        press: PlanePress::default(),
        reference: 512,
        halvings: 8,
    };
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        if flag == "--inner-shell-attached" {
            s.press.inner_shell_attached = true;
            continue;
        }
        let value = args
            .next()
            .unwrap_or_else(|| fail(format!("{flag} needs a value")));
        let number = || -> f64 {
            value
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v >= 0.0)
                .unwrap_or_else(|| fail(format!("{flag}: not a non-negative number: {value}")))
        };
        match flag.as_str() {
            "--volume-passes" => s.press.volume_passes = number() as u32,
            "--friction" => s.press.friction = Some(number()),
            "--reference" => s.reference = (number() as u32).max(2),
            "--halvings" => s.halvings = number() as u32,
            "--speed" => s.press.speed = number(),
            "--bulk-modulus" => s.press.bulk_modulus = number(),
            _ => fail(format!("unknown flag {flag}")),
        }
    }
    s
}

fn main() {
    let settings = parse();
    println!(
        "# index pad pressed by a plane at {} mm/s for {DURATION} s; volume passes {}, bulk modulus {} Pa, friction {}, inner shell {}; reference δ = {:.4} ms",
        settings.press.speed * 1e3,
        settings.press.volume_passes,
        settings.press.bulk_modulus,
        settings
            .press
            .friction
            .map_or("default".to_string(), |m| format!("{m}")),
        if settings.press.inner_shell_attached {
            "on the bone"
        } else {
            "free"
        },
        SAMPLE / settings.reference as f64 * 1e3,
    );
    let (reference, _) = run(SAMPLE / settings.reference as f64, &settings.press);
    println!("| δ ms | RMS mm | max mm | order (RMS) | µs/step |\n|---|---|---|---|---|");
    let mut errors = Vec::new();
    for k in 0..=settings.halvings {
        let division = 1u32 << k;
        if division >= settings.reference {
            break;
        }
        let dt = SAMPLE / division as f64;
        let (samples, us) = run(dt, &settings.press);
        let (rms, max) = error(&samples, &reference);
        let order = errors.last().map_or("".to_string(), |&last: &f64| {
            format!("{:.2}", (last / rms).log2())
        });
        println!(
            "| {:.4} | {rms:.2e} | {max:.2e} | {order} | {us:.0} |",
            dt * 1e3
        );
        errors.push(rms);
    }
    if let (Some(first), Some(last)) = (errors.first(), errors.last())
        && errors.len() > 1
    {
        println!(
            "mean observed order over {} halvings: {:.2}",
            errors.len() - 1,
            (first / last).log2() / (errors.len() - 1) as f64
        );
    }
}
