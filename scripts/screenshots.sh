#!/usr/bin/env bash
# Renders the pictures of README.md and docs/pictures.md from the current code: the viewer (and
# the avian grasp example) under Xvfb on Mesa's software Vulkan (llvmpipe), the panel hidden,
# each picture cropped to the scene. Installs what it needs (with sudo when not root).
#
#   bash scripts/screenshots.sh            # every picture (about 30 minutes after the build)
#   bash scripts/screenshots.sh readme     # only the README's picture and animation
set -euo pipefail
cd "$(dirname "$0")/.."
sudo=""
[ "$(id -u)" -eq 0 ] || sudo=sudo
need=()
command -v Xvfb >/dev/null || need+=(xvfb)
ldconfig -p | grep -q libvulkan.so.1 || need+=(libvulkan1 mesa-vulkan-drivers)
ldconfig -p | grep -q libxkbcommon-x11.so.0 || need+=(libxkbcommon-x11-0)
ldconfig -p | grep -q libXcursor.so.1 || need+=(libxcursor1 libxi6)
command -v xdotool >/dev/null || need+=(xdotool)
# ImageMagick's `magick` or `convert` (a stand-in `convert` that only prints is not enough).
{ command -v magick >/dev/null || convert -version 2>/dev/null | grep -q ImageMagick; } ||
    need+=(imagemagick)
if [ ${#need[@]} -gt 0 ]; then
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${need[@]}"
fi
im() { if command -v magick >/dev/null; then magick "$@"; else convert "$@"; fi; }

export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-/var/tmp/bevy_hand-target}"
# The viewer run from its binary looks for assets/ beside it unless told where they are.
export BEVY_ASSET_ROOT="$PWD"
cargo build --release --features viewer,avian --example hand --example grasp \
    --example pick_and_place --example two_hands
bin="$CARGO_TARGET_DIR/release/examples"
Xvfb :97 -screen 0 1280x800x24 >/dev/null 2>&1 &
xvfb=$!
trap 'kill $xvfb' EXIT
sleep 1
export DISPLAY=:97
img=docs/images
mkdir -p "$img"

# Crops a screenshot to the scene: the background trimmed, a margin kept.
crop() { im "$1" -fuzz 3% -trim +repage -bordercolor '#212329' -border 24 "$1"; }
# The viewer with its panel hidden; the last argument pair is `--screenshot FILE`.
view() {
    "$bin/hand" --no-panel "$@"
    crop "${@: -1}"
}

# The README: the library's power sphere held on a fixed 60 mm ball, seen from the thumb
# side, and the same grasp closing as an animation (36 frames at 15 per second: every other
# rendered frame, each 1/30 s of the hands' time).
GRASP=(--pose "power sphere" --object ball --object-scale 2 --object-at 80,-55,5 --yaw 0.7
    --pitch 0.3 --distance 0.30)
view "${GRASP[@]}" --transition 0.6 --screenshot "$img/readme_grasp.png"
frames=$(mktemp -d)
"$bin/hand" --no-panel "${GRASP[@]}" --transition 0.8 --frames 20 --record "$frames" \
    --record-frames 36 --record-every 2
# One crop for every frame (the union of their scenes), scaled to 480 px wide.
box=$(im "$frames"/frame_*.png -evaluate-sequence max -fuzz 3% -format '%@' info:)
im -delay 7 -loop 0 "$frames"/frame_*.png -crop "$box" +repage -resize 480x \
    -layers Optimize "$img/readme_grasp.gif"
rm -r "$frames"
[ "${1:-}" = readme ] && { ls -l "$img"/readme_*; exit 0; }

# The presets, palm towards the camera.
for preset in rest fist point pinch extend; do
    view --preset "$preset" --screenshot "$img/hand_$preset.png"
done
# The fist from the thumb side with the skin at 35 % opacity: bones and tissue inside; then
# without skin, with the tissue wireframe (the contacts flatten); then the tissue alone.
view --preset fist --yaw 1.75 --pitch 0.1 --skin-opacity 0.35 --screenshot "$img/hand_fist_xray.png"
view --preset fist --yaw 1.75 --pitch 0.1 --no-skin --wireframe \
    --screenshot "$img/hand_fist_contacts.png"
view --preset fist --yaw 1.75 --pitch 0.1 --no-skin --no-bones \
    --screenshot "$img/hand_fist_tissue_only.png"
# A film skin: 20 000 triangles.
view --preset point --triangles 20000 --screenshot "$img/hand_point_20k.png"
# A 30 mm ball pressed into the palm pad, with skin, and without skin with the contact gizmos
# (red nodes held, arrows their forces, 5 mm per newton).
BALL_AT="${BALL_AT:-56,-29,4}"
view --object ball --object-at "$BALL_AT" --yaw -0.9 --pitch 0.1 \
    --screenshot "$img/object_ball_palm.png"
view --object ball --object-at "$BALL_AT" --yaw -0.9 --pitch 0.1 --no-skin \
    --screenshot "$img/object_ball_palm_contacts.png"
# Grasps (the contacts push the joints, objects stop the bones): a fixed 60 mm ball in the
# power sphere, without skin, and a 30 mm cylinder in the large diameter wrap, from the
# little-finger side.
view "${GRASP[@]}" --transition 0.6 --screenshot "$img/grasp_ball.png"
view "${GRASP[@]}" --transition 0.6 --no-skin --screenshot "$img/grasp_ball_contacts.png"
view --pose "large diameter wrap" --transition 0.6 --object cylinder --object-at 105,-45,10 \
    --yaw -1.3 --pitch 0.15 --screenshot "$img/grasp_cylinder.png"
# The tip and lateral pinches of a fixed 20 mm cube, played from their scenario files, the skin
# at 45 % opacity (the cube sits between the pads, inside the skin's outline).
for pinch in tip lateral; do
    view --scenario "assets/scenarios/objects/${pinch}_pinch_cube.ron" --frames 100 --yaw 0.9 \
        --pitch 0.3 --skin-opacity 0.45 --screenshot "$img/pinch_${pinch}_cube.png"
done
# The wrist: flexed 50° seen from the thumb side, and deviated 25° ulnarly seen from the palm.
view --preset rest --wrist 50,0 --yaw 1.75 --pitch 0.1 --distance 0.46 \
    --screenshot "$img/wrist_flexed.png"
view --preset rest --wrist 0,25 --yaw 0.0 --pitch 0.2 --distance 0.46 \
    --screenshot "$img/wrist_ulnar.png"
# The avian scene (examples/grasp.rs): a ball dropped into the cupped hand and grasped, a held
# ball palm down, and the tip and key pinches of a dynamic cube.
grasp() {
    "$bin/grasp" --no-panel "$@"
    crop "${@: -3:1}"
}
grasp --drop ball --close-at 1 --screenshot "$img/grasp_closed_ball.png" --at 4
grasp --drop soft --close-at 1 --screenshot "$img/grasp_soft_ball.png" --at 1.5
grasp --hold --screenshot "$img/grasp_held_palm_down.png" --at 6
grasp --pinch --screenshot "$img/grasp_pinch_cube.png" --at 3
grasp --key-pinch --screenshot "$img/grasp_key_pinch_cube.png" --at 3
# The pick and place (examples/pick_and_place.rs), its contact list shown: the power sphere
# closing on the ball on the table, and the ball carried up and turned.
pick() {
    "$bin/pick_and_place" "$@"
    crop "${@: -3:1}"
}
pick --screenshot "$img/pick_closing.png" --at 2.5
pick --screenshot "$img/pick_carried.png" --at 4.2
# The mouse drags the panel's ball from under the palm up through the middle finger and away
# (xdotool presses on it 50 s in, when the skin is up, and moves it 240 px up and right over
# 6 s); the screenshot is taken about 40 s later. The viewer's septa let the pulp recover;
# without them (`--septum 0`) the pushed pulp may stay folded over its bone.
drag_through() {
    "$bin/hand" --object ball --object-at "$BALL_AT" --frames 330 "$@" &
    local viewer=$!
    sleep 50
    xdotool mousemove 502 498 sleep 1 mousedown 1 sleep 1
    for i in $(seq 1 20); do
        xdotool mousemove $((502 + i * 12)) $((498 - i * 12)) sleep 0.3
    done
    xdotool sleep 1 mouseup 1 mousemove 1200 780
    wait $viewer
}
# Two hands whose tissue touches (examples/two_hands.rs): the fingers interlaced in a clasp, and
# the right index pressing the left palm.
"$bin/two_hands" --screenshot "$img/two_hands_clasp.png" --at 1.5
crop "$img/two_hands_clasp.png"
"$bin/two_hands" --scene press --screenshot "$img/two_hands_press.png" --at 1.0
crop "$img/two_hands_press.png"
"$bin/two_hands" --skin --screenshot "$img/two_hands_clasp_skin.png" --at 1.5
crop "$img/two_hands_clasp_skin.png"
drag_through --septum 0 --screenshot "$img/drag_through_no_septa.png"
drag_through --screenshot "$img/drag_through_septa.png"
ls -l "$img"
