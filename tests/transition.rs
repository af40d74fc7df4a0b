//! Force transitions: linear interpolation at the fixed step (paper §2.3).

use bevy_hand::anatomy::{Digit, TendonKind};
use bevy_hand::skeleton::{ForceError, ForceTable, ForceTransition};

fn table(f: f64) -> ForceTable {
    let mut t = ForceTable::default();
    t[Digit::Index.index()][TendonKind::Fdp.index()] = f;
    t
}

const FDP: (usize, usize) = (1, 3);

#[test]
fn samples_interpolate_linearly_from_f1_to_f2() {
    let mut tr = ForceTransition::settled(table(2.0));
    tr.retarget(&table(12.0), 0.1).unwrap();
    for k in 1..=12 {
        let f = tr.advance(0.01)[FDP.0][FDP.1];
        let s = (k as f64 * 0.01 / 0.1).min(1.0);
        assert!((f - (2.0 + 10.0 * s)).abs() < 1e-12, "sample {k}: {f}");
    }
    assert!(tr.is_settled());
}

#[test]
fn a_new_target_mid_transition_starts_from_the_current_forces() {
    let mut tr = ForceTransition::settled(table(0.0));
    tr.retarget(&table(10.0), 0.1).unwrap();
    for _ in 0..4 {
        tr.advance(0.01);
    }
    let now = tr.current()[FDP.0][FDP.1];
    assert!((now - 4.0).abs() < 1e-12);
    tr.retarget(&table(0.0), 0.2).unwrap();
    let next = tr.advance(0.01)[FDP.0][FDP.1];
    assert!((next - 4.0 * (1.0 - 0.05)).abs() < 1e-12, "no jump: {next}");
}

#[test]
fn zero_duration_jumps_in_one_sample() {
    let mut tr = ForceTransition::default();
    tr.retarget(&table(5.0), 0.0).unwrap();
    assert_eq!(tr.advance(0.01)[FDP.0][FDP.1], 5.0);
}

#[test]
fn bad_forces_are_rejected_and_the_transition_is_kept() {
    let mut tr = ForceTransition::settled(table(3.0));
    tr.retarget(&table(6.0), 0.1).unwrap();
    tr.advance(0.05);
    let before = tr.clone();
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let err = tr.retarget(&table(bad), 0.1).unwrap_err();
        match err {
            ForceError::Negative { digit, tendon, .. }
            | ForceError::NonFinite { digit, tendon, .. } => {
                assert_eq!((digit, tendon), (Digit::Index, TendonKind::Fdp));
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(tr, before);
    }
    assert!(matches!(
        tr.retarget(&table(1.0), -0.5),
        Err(ForceError::BadDuration { .. })
    ));
    assert!(tr.retarget(&table(1.0), f64::NAN).is_err());
    assert_eq!(tr, before);
    assert!(err_text(-2.0).contains("-2 N"));
}

fn err_text(f: f64) -> String {
    ForceTransition::default()
        .retarget(&table(f), 0.1)
        .unwrap_err()
        .to_string()
}
