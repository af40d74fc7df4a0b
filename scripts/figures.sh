#!/usr/bin/env bash
# Regenerates the measured figures of docs/performance.md and docs/accuracy.md. Each command's
# output goes to docs/perf/<name>.txt, headed by the command, the date and the machine, so every
# figure in the docs can be traced to the run that printed it.
#
#   bash scripts/figures.sh            # everything (about an hour on two cores, after the builds)
#   bash scripts/figures.sh --quick    # the benches' per-stage group only, speed against error at
#                                      # resolution 1 only
#   bash scripts/figures.sh NAME...    # only the named runs (see the list below)
#
# This machine class is shared and noisy: compare figures of one run with each other.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-/var/tmp/bevy_hand-target}"
export CARGO_TERM_COLOR=never
out=docs/perf
mkdir -p "$out"

quick=false
only=()
for arg in "$@"; do
    case "$arg" in
        --quick) quick=true ;;
        *) only+=("$arg") ;;
    esac
done

machine="$(uname -m), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
run() {
    local name=$1
    shift
    if [ ${#only[@]} -gt 0 ] && [[ ! " ${only[*]} " =~ " $name " ]]; then
        return
    fi
    echo "== $name: $*"
    {
        echo "# $*"
        echo "# taken $(date -u '+%Y-%m-%d %H:%M UTC') on $machine"
        "$@"
    } >"$out/$name.txt" 2>&1 || {
        echo "   failed: see $out/$name.txt"
        return 1
    }
}

# Speed under motion: the scenario suite, with and without the reaction on the joints.
run suite cargo run -q --release --example simulate -- assets/scenarios/*.ron
run suite_reaction_off cargo run -q --release --example simulate -- assets/scenarios/*.ron \
    --reaction off
# The suite's mean step per scenario, with and without the reaction, against real time.
run suite_plot cargo run -q --release --example suite_plot -- docs/images/suite_means.png \
    "reaction off=$out/suite_reaction_off.txt" "default=$out/suite.txt"
# Harder cases (a child's left hand, δ = 1 ms and 50 ms, resolution 3) and the object scenes.
run bounds_objects cargo run -q --release --example simulate -- assets/scenarios/bounds/*.ron \
    assets/scenarios/objects/*.ron
# The pose library toured by joint targets.
run library_tour cargo run -q --release --example simulate -- \
    assets/scenarios/poses/library_tour.ron
# One hand in a headless App as a game runs it, and avian beside it.
run app_motion cargo run -q --release --example app_motion
run avian_drop cargo run -q --release --features avian --example avian_drop
# The skin at 2k, 20k and 100k triangles.
run skin_timing cargo run -q --release --example skin_timing
# The fingertip press: force and contact area against compression.
run press cargo run -q --release --example press -- --csv docs/perf/press.csv \
    --plot docs/images/press.png
# Convergence in contact as δ halves.
run contact_convergence cargo run -q --release --example contact_convergence
# Kapandji's test and the planned pinches.
run opposition cargo run -q --release --example opposition
# The tests that print what they check: analytic equilibria, round trips, balances, bounds.
run tests cargo test -q --release --test inverse --test wrist --test pressure --test reaction \
    --test soft_body --test opposition --test pinch --test skin --test poses --test objects \
    --test contact_forces --test tissue --test sweep_through --test app --test app_objects \
    --test contact_convergence --test equilibrium -- --nocapture --test-threads=1
run tests_avian cargo test -q --release --features avian --test avian -- --nocapture \
    --test-threads=1
# Speed against error: every integrator against a converged reference (writes
# docs/speed_vs_error.{csv,md} and its plots); --quick at resolution 1 only.
if $quick; then
    run speed_vs_error cargo run -q --release --example speed_vs_error -- --quick
    run bench_stages cargo bench -q --bench stages -- "stage/"
else
    run speed_vs_error cargo run -q --release --example speed_vs_error
    run benches cargo bench -q --bench stages --bench equilibrium
fi
ls -l "$out"
