# sysincludes.awk - the system #include lines that a set of sources reaches through the tree's own headers (for tests/check_packages.sh)
# SPDX-License-Identifier: MIT
#
# usage: awk -v incs="DIR..." -v srcs="FILE..." -f tests/sysincludes.awk
# incs: the compile command's -I / -iquote directories, in order; srcs: its sources.
# Follows #include "x" (the including file's directory, then incs) and #include <x> found in
# incs (the tree's own headers) from every source; every other #include is a system one.
# Prints "S<TAB>#include <x>" once per system include, in the order first met (the order the
# sources include them, which some headers need: cmocka.h after stdarg.h), and "F<TAB>source"
# for a source that reaches an include this cannot follow as such (one inside an #if other than
# the include guard, or a macro): the caller preprocesses that source on its own.
BEGIN {
    ni = split(incs, I, " ")
    ns = split(srcs, S, " ")
    for (k = 1; k <= ns; k++) {
        src = S[k]; nq = 0; delete seen; bad = 0
        q[++nq] = norm(src); seen[q[nq]] = 1
        for (h = 1; h <= nq; h++) scan(q[h])
        if (bad) print "F\t" src
    }
}
function norm(p,   n, a, o, i, m) {
    n = split(p, a, "/"); m = 0
    for (i = 1; i <= n; i++) {
        if (a[i] == "." || (a[i] == "" && i > 1)) continue
        if (a[i] == ".." && m > 0 && o[m] != "..") { m--; continue }
        o[++m] = a[i]
    }
    p = ""
    for (i = 1; i <= m; i++) p = p (i > 1 ? "/" : "") o[i]
    return p
}
function dirof(f) { return f ~ /\// ? substr(f, 1, match(f, /\/[^\/]*$/) - 1) : "." }
function exists(f,   r, x) { r = (getline x < f); if (r >= 0) close(f); return r >= 0 }
function resolve(name, from, quote,   i, c) {
    if (quote) { c = norm(dirof(from) "/" name); if (exists(c)) return c }
    for (i = 1; i <= ni; i++) { c = norm(I[i] "/" name); if (exists(c)) return c }
    return ""
}
# the includes of one file, cached: inc[f, j] = "Q name" | "A name" | "M" (macro), cond[f, j]
function parse(f,   line, depth, guard, ndir, first, name, kind, n) {
    if (f in parsed) return
    parsed[f] = 1; n = 0; depth = 0; guard = 0; ndir = 0
    while ((getline line < f) > 0) {
        if (line !~ /^[ \t]*#/) continue
        ndir++
        if (ndir == 1 && line ~ /^[ \t]*#[ \t]*ifndef[ \t]/) { first = line; sub(/^[ \t]*#[ \t]*ifndef[ \t]+/, "", first); sub(/[ \t].*/, "", first) }
        if (ndir == 2 && first != "" && line ~ ("^[ \t]*#[ \t]*define[ \t]+" first "([ \t]|$)")) guard = 1
        if (line ~ /^[ \t]*#[ \t]*if/) { depth++; continue }
        if (line ~ /^[ \t]*#[ \t]*endif/) { depth--; continue }
        if (line !~ /^[ \t]*#[ \t]*include/) continue
        name = line; sub(/^[ \t]*#[ \t]*include[ \t]*/, "", name)
        if (name ~ /^"/) { kind = "Q"; sub(/^"/, "", name); sub(/".*/, "", name) }
        else if (name ~ /^</) { kind = "A"; sub(/^</, "", name); sub(/>.*/, "", name) }
        else kind = "M"
        n++; inc[f, n] = kind " " name; cond[f, n] = depth - (ndir > 1 && guard ? 1 : 0) > 0
    }
    close(f); ninc[f] = n
}
function scan(f,   j, kind, name, r) {
    parse(f)
    for (j = 1; j <= ninc[f]; j++) {
        kind = substr(inc[f, j], 1, 1); name = substr(inc[f, j], 3)
        if (kind == "M") { bad = 1; continue }
        r = resolve(name, f, kind == "Q")
        if (r != "") { if (!(r in seen)) { seen[r] = 1; q[++nq] = r }; continue }
        if (cond[f, j]) { bad = 1; continue }
        line = kind == "Q" ? "#include \"" name "\"" : "#include <" name ">"
        if (!(line in out)) { out[line] = 1; print "S\t" line }
    }
}
