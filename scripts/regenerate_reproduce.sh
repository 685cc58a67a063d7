#!/usr/bin/env bash
# Regenerates docs/reproduce/ from a built sliver: for each experiment, runs `sliver reproduce NAME`,
# copies its plots, summary.json and certificate files into docs/reproduce/NAME/, and replaces the table
# between the markers "<!-- begin table NAME -->" and "<!-- end table NAME -->" of docs/reproduce/README.md
# with the table the binary printed. tests/test_reproduce_docs.cpp fails when the committed tables and
# the binary's output differ. Usage: scripts/regenerate_reproduce.sh [path/to/sliver] [NAME...]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$root/build/app/sliver}"
shift || true
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(ismc-motor ismo-motor ito-scalar adaptive-tutorial adaptive-pneumatic boundary-layer-cart ftsmc-pendulum hosm-differentiator hosm-controllers dnn-furuta dnn-ozonation)
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
readme="$root/docs/reproduce/README.md"
for name in "${names[@]}"; do
  echo "regenerating $name" >&2
  "$bin" reproduce "$name" --out "$tmp/$name" --quiet > "$tmp/$name.md"
  dest="$root/docs/reproduce/$name"
  rm -rf "$dest"
  mkdir -p "$dest"
  cp "$tmp/$name"/*.png "$tmp/$name/summary.json" "$dest/"
  for f in "$tmp/$name"/certificate_*.json; do
    [ -e "$f" ] && cp "$f" "$dest/"
  done
  # The table rows only (the binary prints "## NAME" and a blank line first).
  grep '^|' "$tmp/$name.md" > "$tmp/$name.rows"
  grep -q "^<!-- begin table $name -->\$" "$readme" || { echo "no table markers for $name in $readme" >&2; exit 1; }
  awk -v name="$name" -v rows="$tmp/$name.rows" '
    $0 == "<!-- begin table " name " -->" { print; while ((getline line < rows) > 0) print line; skip = 1; next }
    $0 == "<!-- end table " name " -->" { skip = 0 }
    !skip { print }' "$readme" > "$tmp/README.md"
  cp "$tmp/README.md" "$readme"
done
