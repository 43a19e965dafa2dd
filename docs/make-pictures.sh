#!/usr/bin/env bash
# Regenerates every picture in the README and docs/ from the code (nothing is drawn by hand).
# Needs: a release build, the CPU Vulkan driver, Xvfb and Chromium (the packages of .ci/run), ImageMagick's `convert`,
# and for the recording picture the rerun viewer (python3 -m venv v && v/bin/pip install rerun-sdk==0.36.3;
# pass its path as RERUN=v/bin/rerun).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release
bin=target/release/dorsal
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-$(mktemp -d)}
chmod 700 "$XDG_RUNTIME_DIR"

# The thesis's studies, both models (docs/report/*.png and report.md).
$bin report --out docs/report

# The 3D scene, offscreen: a 10° turn with the fin 0.15 m forward, counter-rotated to −10°.
$bin screenshot --out docs/images/scene.png --rudder 10 --dorsal-x 0.15 --dorsal-angle -10 --size 1280x720

# The viewer lab, whole window (panels included), offscreen: a 10/10 zig-zag with the counter-rotated fin, the ghost
# without it, 8 s in.
$bin screenshot --panel --maneuver zigzag --ghost --at 8 --dorsal-x 0.15 --dorsal-angle -10 --size 1600x900 \
  --out docs/images/viewer.png
# The same at a classroom projector's 1280×720: the windows beside the vehicle, the side panel scrolling.
$bin screenshot --panel --maneuver zigzag --ghost --at 8 --dorsal-x 0.15 --dorsal-angle -10 --size 1280x720 \
  --out docs/images/viewer-1280x720.png

# Every scenario of the lab's menu at a classroom projector's 1280×720, 20 s in (the time tests/lab.rs checks them
# at: no window covers another's text, the free-body labels clear of each other and of the arcs), or at its end
# where it stops sooner (the zig-zag's overshoot stops at its last check, 9.3 s).
mkdir -p docs/images/scenarios
for scenario in assets/scenarios/*.toml; do
  name=$(basename "$scenario" .toml)
  at=20
  [ "$name" = zigzag-overshoot ] && at=9
  $bin screenshot --panel --maneuver "$scenario" --at $at --size 1280x720 --out "docs/images/scenarios/$name.png"
done

# A recording in the rerun viewer under Xvfb (rerun's own --screenshot-to; halved from its 2x HiDPI capture).
if [ -n "${RERUN:-}" ]; then
  tmp=$(mktemp -d)
  $bin turn --rudder 10 --dorsal-x 0.15 --dorsal-angle -10 --rrd "$tmp/turn.rrd" > /dev/null
  XDG_CONFIG_HOME="$tmp/config" XDG_DATA_HOME="$tmp/data" xvfb-run -a -s "-screen 0 1600x900x24" \
    "$RERUN" "$tmp/turn.rrd" --window-size 1600x900 --screenshot-to "$tmp/rerun.png" ||
    true # rerun 0.36.3 saves the screenshot, then panics while quitting
  test -s "$tmp/rerun.png"
  convert "$tmp/rerun.png" -resize 50% docs/images/rerun.png
fi

# The FMU in FMPy (notebook 9's figure): a PID heading loop written around the exported FMU against dorsal's own
# autopilot. Needs a Python with the package and FMPy (pip install ./python[test]; pass it as PYTHON=venv/bin/python).
if [ -n "${PYTHON:-}" ]; then
  DORSAL_CLI="$PWD/$bin" DORSAL_FIGURE="$PWD/docs/images/fmu-pid-loop.png" \
    "$PYTHON" -m pytest --nbmake notebooks/09-your-own-autopilot-around-the-fmu.ipynb -q -p no:cacheprovider
fi

# The lab as a web page in headless Chromium (Debian's chromium, SwiftShader's WebGL2): the browser test's last frame,
# the zig-zag it picked with the keyboard.
web/build.sh
(cd web/test && npm ci --no-audit --no-fund)
node web/test/browser-test.mjs --screenshot docs/images/web.png
