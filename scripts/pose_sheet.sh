#!/usr/bin/env bash
# Renders every pose of assets/poses/library.poses.ron with the skin (the viewer under Xvfb
# on Mesa's software Vulkan, as scripts/screenshots.sh does), held by joint targets: one PNG
# per pose in docs/images/poses/, the panel hidden and each cropped to the scene.
#
#   bash scripts/pose_sheet.sh
set -euo pipefail
cd "$(dirname "$0")/.."
sudo=""
[ "$(id -u)" -eq 0 ] || sudo=sudo
if ! command -v Xvfb >/dev/null || ! ldconfig -p | grep -q libvulkan.so.1 ||
    ! { command -v magick >/dev/null || convert -version 2>/dev/null | grep -q ImageMagick; }; then
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq mesa-vulkan-drivers libvulkan1 \
        xvfb libxcursor1 libxi6 libxkbcommon-x11-0 imagemagick
fi
im() { if command -v magick >/dev/null; then magick "$@"; else convert "$@"; fi; }
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-/var/tmp/bevy_hand-target}"
# The viewer run from its binary looks for assets/ beside it unless told where they are.
export BEVY_ASSET_ROOT="$PWD"
cargo build --release --features viewer,avian --example hand
Xvfb :98 -screen 0 1280x800x24 >/dev/null 2>&1 &
xvfb=$!
trap 'kill $xvfb' EXIT
sleep 1
mkdir -p docs/images/poses
grep -o 'name: "[^"]*"' assets/poses/library.poses.ron | sed 's/name: "\(.*\)"/\1/' |
    while read -r pose; do
        slug=$(echo "$pose" | tr ' ' '_')
        DISPLAY=:98 "$CARGO_TARGET_DIR/release/examples/hand" --no-panel --pose "$pose" \
            --frames 90 --screenshot "docs/images/poses/$slug.png"
        im "docs/images/poses/$slug.png" -fuzz 3% -trim +repage -bordercolor '#212329' \
            -border 24 "docs/images/poses/$slug.png"
    done
