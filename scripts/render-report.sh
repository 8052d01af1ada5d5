#!/bin/sh
# Renders an HTML report (default: ferrocam-out/report.html, as `ferrocam demo` writes it)
# to PNG with headless Chromium and fails if the page logs a console error.
# Usage: scripts/render-report.sh [REPORT.html] [OUT.png]
# Exit status: 0 rendered cleanly, 1 console error or no PNG, 77 chromium not installed
# (skipped; install Debian's `chromium` package).
set -eu
report=${1:-ferrocam-out/report.html}
png=${2:-${report%.html}.png}
browser=$(command -v chromium || command -v chromium-browser || command -v google-chrome || true)
if [ -z "$browser" ]; then
    echo "render-report: skipped, no chromium found (apt-get install chromium)" >&2
    exit 77
fi
[ -f "$report" ] || { echo "render-report: no such file: $report" >&2; exit 1; }
log=$(mktemp)
profile=$(mktemp -d)
trap 'rm -rf "$log" "$profile"' EXIT
url="file://$(cd "$(dirname "$report")" && pwd)/$(basename "$report")"
# --enable-logging=stderr --v=0 makes Chromium print every console message as
# "CONSOLE(line)" (level and text); an HTML report must produce none.
# The network flags keep Chromium from calling home (refused on a closed network).
"$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars \
    --disable-background-networking --disable-component-update --disable-sync \
    --disable-quic --no-first-run \
    --user-data-dir="$profile" --enable-logging=stderr --v=0 \
    --window-size=1200,5200 --screenshot="$png" "$url" 2>"$log" >/dev/null || true
if grep -q 'CONSOLE' "$log"; then
    echo "render-report: console messages in $report:" >&2
    grep 'CONSOLE' "$log" >&2
    exit 1
fi
[ -s "$png" ] || { echo "render-report: chromium wrote no $png" >&2; cat "$log" >&2; exit 1; }
echo "render-report: $report -> $png"
