#!/bin/bash
# Profiles egui's demo dragged at n = 2 in a real window under Xvfb (perf, 12 s, the Widget
# Gallery's title bar dragged round a circle at 60 pointer events a second) and prints where
# the app's CPU time went, by part of the tick. Needs perf, xdotool, bc, python3, xvfb-run.
#
#   cargo build --release --all-features --examples
#   env -u WAYLAND_DISPLAY xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" docs/tools/profile-drag.sh [GRID]
set -euo pipefail
grid="${1:-2}"
out="${TMPDIR:-/tmp}/frameless-drag.perf"
app=./target/release/examples/egui_demo
[ -x "$app" ] || { echo "build the examples first: cargo build --release --all-features --examples" >&2; exit 1; }
drag() {
  sleep 2.5
  local wid; wid=$(xdotool search --name "frameless: egui demo" | head -1)
  eval "$(xdotool getwindowgeometry --shell "$wid")"
  local cx=$((X + 880)) cy=$((Y + 57))
  xdotool mousemove "$cx" "$cy" mousedown 1
  for i in $(seq 0 479); do
    local a; a=$(echo "$i/120*6.2832" | bc -l)
    xdotool mousemove "$(echo "$cx + 130*s($a)" | bc -l | cut -d. -f1)" \
      "$(echo "$cy + 130*(1-c($a))*0.6" | bc -l | cut -d. -f1)"
    sleep 0.0166
  done
  xdotool mouseup 1
}
drag &
perf record -q -F 499 -g -o "$out" -- "$app" --grid "$grid" --seconds 12 > /dev/null
wait
perf report -i "$out" --no-children --sort dso,symbol --stdio -g none 2>/dev/null | python3 -c '
import re, sys
rules = [
    ("band cost estimates", ["estimate_row_costs"]),
    ("painting (the rasterizer)", ["frameless::raster", "paint::egui::draw::", "paint::egui::shading"]),
    ("egui damage hashing", ["paint::egui::damage"]),
    ("mesh preparation and reuse", ["paint::egui::prepare", "paint::egui::reuse", "set_frame", "occlusion", "ConvexPolygon::new_in", "ConvexPolygon::inscribed"]),
    ("resolve and clear", ["frameless::resolve", "clear_region", "fill_rgba", "PhaseTarget"]),
    ("present (into the window buffer)", ["frameless::present"]),
    ("tick planning", ["frameless::tiles", "frameless::compositor", "frameless::schedule"]),
    ("thread dispatch (rayon)", ["rayon", "bands::", "crossbeam"]),
    ("egui: layout, widgets, tessellation", ["egui::", "epaint::", "emath::", "ecolor::", "egui_demo_lib", "egui_winit", "skrifa", "read_fonts", "harfrust"]),
    ("allocation (egui and winit)", ["malloc", "free", "realloc", "_int_", "alloc::"]),
    ("memcpy, memcmp", ["memmove", "memcpy", "memcmp", "memset"]),
    ("kernel (scheduling, the X socket, page faults)", ["[kernel"]),
    ("X11 client, softbuffer, winit", ["x11rb", "libX", "libxcb", "softbuffer", "winit", "calloop", "polling"]),
]
parts = {}
for line in sys.stdin:
    m = re.match(r"\s*([\d.]+)%\s+(\S+)\s+\[.\]\s+(.*)", line)
    if not m:
        continue
    where = m.group(2) + " " + m.group(3)
    name = next((n for n, keys in rules if any(k in where for k in keys)), "other")
    parts[name] = parts.get(name, 0.0) + float(m.group(1))
print("| part of the drag | share of the app'"'"'s samples |")
print("|---|---|")
for name, share in sorted(parts.items(), key=lambda p: -p[1]):
    print(f"| {name} | {share:.0f}% |")
'
