#!/bin/sh
# check_layers.sh - every #include "..." of the tracked C sources runs down the layers of docs/layers.md (or within one part of a row)
# SPDX-License-Identifier: MIT
#
# The table of docs/layers.md ("| N | `path/` `path` ... | what |") is the order. Each tracked
# .c/.h file lies in the part whose path is the longest prefix of its name (a path ending in / is
# a folder, else one file). Fails (exit 1), naming file and line, on an include that names no
# file from the top of the tree, on one of a higher layer, on one across two parts of a row, and
# on a source in no part. Files: `git ls-files` (without git: every .c/.h outside build/).
# --table: print the table as read.
set -u
cd "$(dirname "$0")/.." || exit 2
doc=docs/layers.md
[ -f "$doc" ] || { echo "check_layers: $doc missing"; exit 1; }
tmp=$(mktemp -d) || exit 2
trap 'rm -rf "$tmp"' EXIT

# the table: one line "layer path" per part
awk -F'|' '/^\| *[0-9]+ *\|/ {
    n = $2; gsub(/ /, "", n); s = $3
    while (match(s, /`[^`]+`/)) { print n, substr(s, RSTART + 1, RLENGTH - 2); s = substr(s, RSTART + RLENGTH) }
}' "$doc" >"$tmp/parts"
[ -s "$tmp/parts" ] || { echo "check_layers: $doc: no table rows '| N | \`path\` ... |'"; exit 1; }
if [ "${1:-}" = "--table" ]; then cat "$tmp/parts"; exit 0; fi

if git ls-files '*.c' '*.h' >"$tmp/files" 2>/dev/null && [ -s "$tmp/files" ]; then :; else
    find . \( -name '*.c' -o -name '*.h' \) ! -path './build/*' ! -path './.git/*' | sed 's|^\./||' | sort >"$tmp/files"
fi
# every file with its includes: "F file" then "I line path" per include; "E path" for each existing path
while IFS= read -r f; do
    [ -f "$f" ] || continue
    echo "F $f"
    awk '/^[ \t]*#[ \t]*include[ \t]*"/ { s = $0; sub(/^[^"]*"/, "", s); sub(/".*/, "", s); print "I", NR, s }' "$f"
done <"$tmp/files" >"$tmp/incs"
awk '{ print "E", $0 }' "$tmp/files" >"$tmp/exist"

awk -v doc="$doc" '
FILENAME == ARGV[1] { layer[++np] = $1; path[np] = $2; next }
FILENAME == ARGV[2] { exists[$2] = 1; next }
function part(f,   i, best, bl) {
    best = 0; bl = -1
    for (i = 1; i <= np; i++) {
        p = path[i]
        if ((substr(p, length(p)) == "/" && substr(f, 1, length(p)) == p) || f == p)
            if (length(p) > bl) { bl = length(p); best = i }
    }
    return best
}
$1 == "F" { file = $2; fp = part(file); nfiles++
            if (!fp) { printf "%s: in no layer (add its folder to the table of %s)\n", file, doc; bad++ }
            next }
$1 == "I" && fp {
    inc = $3; ninc++
    if (!(inc in exists)) {
        printf "%s:%s includes %s: no such file from the top of the tree (name it from the repository root)\n", file, $2, inc; bad++; next
    }
    ip = part(inc)
    if (!ip) next   # reported as in no layer
    if (layer[ip] + 0 > layer[fp] + 0) {
        printf "%s:%s includes %s (layer %s) from layer %s\n", file, $2, inc, layer[ip], layer[fp]; bad++
    } else if (layer[ip] == layer[fp] && ip != fp) {
        printf "%s:%s includes %s (layer %s, %s) from layer %s, %s: the parts of a row do not include one another\n", file, $2, inc, layer[ip], path[ip], layer[fp], path[fp]; bad++
    }
}
END {
    if (bad) { printf "check_layers: FAIL: %d include(s) against the layers of %s\n", bad, doc; exit 1 }
    printf "check_layers: %d includes in %d files run down the %d layers of %s\n", ninc, nfiles, layer[np], doc
}' "$tmp/parts" "$tmp/exist" "$tmp/incs"
