#!/usr/bin/env bash
# Opens a report in headless Chromium (Debian: chromium-headless-shell or chromium) and checks
# that every <img> loaded (complete, with a natural width). (No ampersand in the script: awk
# would read it as the matched text.) A copy of index.html with a small
# script is written next to it and removed afterwards; the report itself is not changed.
# usage: check_report_images.sh REPORT_DIR/index.html [MIN_IMAGES]
# exit 0: all loaded; 1: an image failed or too few; 77: no Chromium here (skipped).
set -euo pipefail
index=$(realpath "$1")
min_images=${2:-1}
browser=$(command -v chromium-headless-shell || command -v chromium || true)
if [ -z "$browser" ]; then
  echo "no headless Chromium (apt-get install chromium-headless-shell): browser check skipped"
  exit 77
fi
probe=$(dirname "$index")/.image-check-$$.html
trap 'rm -f "$probe"' EXIT
script='<script>window.addEventListener("load", () => {
  const broken = [...document.images].filter(i => !i.complete || i.naturalWidth === 0);
  document.body.setAttribute("data-images", document.images.length);
  document.body.setAttribute("data-broken", broken.map(i => i.getAttribute("src")).join(" "));
});</script>'
awk -v script="$script" '{ sub("</body>", script "</body>"); print }' "$index" > "$probe"
body=$(timeout 300 "$browser" --headless --no-sandbox --disable-gpu --virtual-time-budget=20000 \
  --dump-dom "file://$probe" 2>/dev/null | grep -o '<body[^>]*>' || true)
images=$(sed -n 's/.*data-images="\([0-9]*\)".*/\1/p' <<<"$body")
broken=$(sed -n 's/.*data-broken="\([^"]*\)".*/\1/p' <<<"$body")
if [ -z "$images" ]; then echo "FAIL: $browser did not run the check on $index"; exit 1; fi
if [ -n "$broken" ]; then echo "FAIL: images that did not load in $browser: $broken"; exit 1; fi
if [ "$images" -lt "$min_images" ]; then echo "FAIL: $images images, expected >= $min_images"; exit 1; fi
echo "all $images images load in $(basename "$browser")"
