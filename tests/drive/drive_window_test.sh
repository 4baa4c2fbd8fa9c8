#!/usr/bin/env bash
# cdds drive in a real window under Xvfb, without a person: a script holds the up arrow through
# door_open's door with the cdds assistance; the drive reaches the goal, is written like an
# evaluation run, and the screenshot shows the chair (its colour where the chair is) and the
# LiDAR's beams. Needs Xvfb (tools/install-deps.sh).
set -euo pipefail
cdds=${CDDS_BINARY:?}
repo=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
xvfb_pid=""
cleanup() { [ -z "$xvfb_pid" ] || kill "$xvfb_pid" 2> /dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
command -v Xvfb > /dev/null || fail "Xvfb not installed (tools/install-deps.sh)"
display=""
for n in $(seq 90 140); do  # a free display number
  [ -e /tmp/.X11-unix/X$n ] || [ -e /tmp/.X$n-lock ] || { display=$n; break; }
done
[ -n "$display" ] || fail "no free X display"
Xvfb ":$display" -screen 0 1280x1024x24 -nolisten tcp > "$work/xvfb.log" 2>&1 &
xvfb_pid=$!
for _ in $(seq 100); do [ -e /tmp/.X11-unix/X$display ] && break; sleep 0.05; done
export DISPLAY=:$display

# A PNG screenshot's pixels (8-bit RGB, filter 0 rows, as cdds drive writes them), for the checks below.
cat > "$work/png_rgb.py" << 'EOF2'
import struct, zlib
def read(path):
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, w, h = 8, b"", 0, 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h = struct.unpack(">II", body[:8])
        if kind == b"IDAT":
            idat += body
        pos += 12 + n
    return w, h, zlib.decompress(idat)
EOF2
export PYTHONPATH="$work"

cat > "$work/script.txt" << 'EOF2'
# hold the stick forward; the assistance steers through the door
0.0 key up down
40 quit
EOF2
cd "$repo"
out=$("$cdds" drive --world worlds/eval/door_open.yaml --script "$work/script.txt" \
  --out "$work/drive" --screenshot "$work/shot.png" --speed 8) || fail "cdds drive failed: $out"
echo "$out"
outcome=$(awk -F, 'NR == 2 { print $7 }' "$work/drive/results.csv")
[ "$outcome" = goal ] || fail "outcome $outcome, expected goal"
[ "$(wc -l < "$work/drive/drive.csv")" -gt 50 ] || fail "drive.csv too short"
ls "$work/drive/trajectories/"*.svg > /dev/null || fail "no trajectory picture"
pixel=$(echo "$out" | sed -n 's/.*pixel (\([0-9]*\), \([0-9]*\)).*/\1 \2/p')
[ -n "$pixel" ] || fail "no chair pixel in: $out"
/usr/bin/python3 - "$work/shot.png" $pixel << 'EOF2'
import sys
from png_rgb import read
w, h, raw = read(sys.argv[1])
stride = 3 * w + 1
def px(x, y):
    i = y * stride + 1 + 3 * x
    return tuple(raw[i:i + 3])
cx, cy = int(sys.argv[2]), int(sys.argv[3])
chair, beam = (31, 119, 180), (255, 140, 0)
assert px(cx, cy) == chair or any(px(cx + dx, cy + dy) == chair for dx in (-2, 2) for dy in (-2, 2)), \
    f"no chair colour at the chair's pixel ({cx}, {cy}): {px(cx, cy)}"
counts = {}
for y in range(h):
    for x in range(0, w, 2):
        c = px(x, y)
        counts[c] = counts.get(c, 0) + 1
assert counts.get(chair, 0) > 200, f"chair pixels: {counts.get(chair, 0)}"
assert counts.get(beam, 0) > 200, f"beam pixels: {counts.get(beam, 0)}"
print(f"screenshot {w}x{h}: chair {counts[chair]} and beam {counts[beam]} pixels (every second column)")
EOF2
# Among people (worlds/people): the screenshot shows them, cyan for those who yield.
printf '0.0 key up down\n2 quit\n' > "$work/people.txt"
"$cdds" drive --world worlds/people/lobby_yield.yaml --script "$work/people.txt" \
  --out "$work/people" --screenshot "$work/people.png" --speed 8 > /dev/null ||
  fail "cdds drive among people failed"
/usr/bin/python3 - "$work/people.png" << 'EOF2'
import sys
from png_rgb import read
w, h, raw = read(sys.argv[1])
person = bytes((23, 190, 207))
count = sum(raw[y * (3 * w + 1) + 1:(y + 1) * (3 * w + 1)].count(person) for y in range(h))
assert count > 2000, f"person pixels: {count}"
print(f"people screenshot: {count} person pixels")
EOF2
# Bad script lines are errors naming the line.
printf '0 key jump down\n' > "$work/bad.txt"
if "$cdds" drive --world worlds/eval/door_open.yaml --script "$work/bad.txt" --out "$work/x" \
  2> "$work/err"; then fail "a bad script was accepted"; fi
grep -q "bad.txt:1: unknown key \"jump\"" "$work/err" || fail "bad script message: $(cat "$work/err")"
echo "drive_window_test: ok"
