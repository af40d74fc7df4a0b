#!/usr/bin/env bash
# Prints one SHA-256 per scenario run: the runner's per-step CSV (angles, contacts,
# penetration, volume, forces) without its timing columns. Two trees whose physics is the same
# print the same lines; run it before and after a change that should not alter the physics.
#
#   bash scripts/fingerprint.sh > before.txt; …; bash scripts/fingerprint.sh | diff before.txt -
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-/var/tmp/bevy_hand-target}"
cargo build -q --release --example simulate
bin="$CARGO_TARGET_DIR/release/examples/simulate"
out=$(mktemp -d)
trap 'rm -r "$out"' EXIT
run() {
    local name=$1
    shift
    "$bin" "$@" --csv "$out/run.csv" >/dev/null
    # Columns 3–7 are stage times (µs): they differ between runs of the same physics.
    printf '%s %s\n' "$(cut -d, -f1,2,8- "$out/run.csv" | sha256sum | cut -c1-16)" "$name"
}
for s in assets/scenarios/*.ron assets/scenarios/objects/*.ron assets/scenarios/bounds/child_left.ron \
    assets/scenarios/bounds/dt_50ms.ron; do
    run "$s" "$s"
done
run "swept fist_release" assets/scenarios/fist_release.ron --schedule swept
run "global fist_release" assets/scenarios/fist_release.ron --schedule global
run "global power_grasp" assets/scenarios/objects/power_grasp_ball.ron --schedule global
run "swept power_grasp" assets/scenarios/objects/power_grasp_ball.ron --schedule swept
run "frictional tip_pinch" assets/scenarios/objects/tip_pinch_cube.ron --contacts frictional
run "reaction off ball_push" assets/scenarios/objects/ball_push_palm.ron --reaction off
