#!/usr/bin/env bash
# A screenshot of the report as a browser shows it, for looking at changes to
# the page: tools/report-screenshot.sh [REPORT_DIR] [RUN_FOLDER] [OUT.png]
# With a run folder (as in the page's links, e.g. kim-hexaslide-circle/protected)
# that run is shown alone, open, with its replay loaded.
set -euo pipefail
dir="${1:-report}"
run="${2:-}"
out="${3:-report-screenshot.png}"
browser="${HEXAPOD_CHROMIUM:-chromium}"
url="file://$(cd "$dir" && pwd)/index.html"
if [ -n "$run" ]; then url="$url#only=$run"; fi
"$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars \
  --virtual-time-budget=8000 --window-size=1400,${HEXAPOD_SCREENSHOT_HEIGHT:-1600} \
  --screenshot="$out" "$url" >/dev/null 2>&1
echo "$out"
