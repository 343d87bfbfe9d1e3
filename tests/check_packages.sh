#!/bin/sh
# check_packages.sh - every file the build and the tests take from outside the repository comes from a package tests/deps.sh brings
# SPDX-License-Identifier: MIT
#
# A fresh Debian 12 root has only the required set, apt, build-essential and git; `make test`
# installs the list of tests/deps.sh (no recommends). So every file used from outside the
# repository must belong to a package in the dependency closure of those. The files:
#   - every header the compilers read: each compile command of every .PHONY goal (make -n into
#     an empty build directory), grouped by flags; per group the system includes its sources
#     reach (tests/sysincludes.awk) preprocessed with -M, which lists the system headers;
#   - every library, start file and linker input: one link of each kind rerun with
#     -Wl,--trace; and the compilers' own programs (cc1, as, ld, collect2, lto-wrapper);
#   - every program the scripts call (tests/*.sh, tests/*/*.sh, .ci/run, the recipes, the
#     makefiles' $(shell)): their command words (tests/shwords.awk) resolved with `command -v`,
#     and the absolute paths they name; a command word that is not installed fails, and so
#     does a word of the guest's busybox /init that is no busybox applet.
# Each is mapped to its package (dpkg -S; /bin and /usr/bin alike; the symlink and the file it
# leads to) and the package must be in the closure (apt-cache depends --recurse, the first
# alternative of each or-group). tests/fresh.sh (make test-fresh) is checked against the list
# plus `tests/deps.sh --list-fresh`. Self-test: with libnewlib-arm-none-eabi left out of the
# list the check must fail on math.h, with libxml2-utils left out on xmllint (the list is
# replaced as BIPED_DEPS_PKGS replaces it). Needs the build (make test-build) for the links.
set -u
BUILD=${BUILD:-build}
for t in dpkg dpkg-query apt-cache make awk realpath; do
    command -v "$t" >/dev/null 2>&1 || { echo "check_packages: '$t' not found: not a Debian system"; exit 77; }
done
start=$(date +%s)
# CHECK_PACKAGES_KEEP=DIR keeps the intermediate files there
if [ -n "${CHECK_PACKAGES_KEEP:-}" ]; then T=$CHECK_PACKAGES_KEEP; rm -rf "$T"; mkdir -p "$T" || exit 1
else T=$(mktemp -d); trap 'rm -rf "$T"' EXIT; fi
fail() { echo "check_packages: FAIL: $*"; exit 1; }
tm() { [ -n "${CHECK_PACKAGES_TIMES:-}" ] && echo "  $(( $(date +%s) - start )) s: $*" >&2; }
# functions of the scripts that run an argument as shell code (their quoted argument is scanned)
CODEW="eval trap check wait_until in_root"
for f in check wait_until in_root; do
    grep -q "^$f()" tests/*.sh tests/*/*.sh || fail "CODEW names '$f', which no script defines any more"
done

# --- 1. the recipes, and the compile and link commands in them --------------------------------
# every .PHONY goal but `test` (its sub-make would print test-build a second time), made with
# -n into an empty build directory (so every recipe prints), then pointed at $BUILD
goals=$(sed -n 's/^\.PHONY:\(.*\)/\1/p' Makefile */*.mk | tr ' ' '\n' | grep -v '^$' | grep -vx test | sort -u)
make -n --no-print-directory BUILD="$T/b" $goals >"$T/recipes.raw" 2>"$T/make.err" ||
    fail "make -n $(echo $goals) failed: $(tail -n 3 "$T/make.err")"
# one command per line (backslash-newline joined)
awk -v from="$T/b/" -v to="$BUILD/" '/^make(\[[0-9]+\])?: / { next } { while (sub(/\\$/, "")) { l = $0; if ((getline nx) <= 0) break; $0 = l nx }
    while ((i = index($0, from)) > 0) $0 = substr($0, 1, i - 1) to substr($0, i + length(from)); print }' "$T/recipes.raw" >"$T/recipes.txt"
tm "make -n"
# the programs $(shell ...) runs while make reads the makefiles
shellcmds=$(grep -ho '\$(shell [^ )]*' Makefile */*.mk | sed 's/^\$(shell //' | sort -u)
vars=$(echo "$shellcmds" | sed -n 's/^\$(\([A-Za-z_]*\))$/\1/p' | tr '\n' ' ')
{
    echo "$shellcmds" | grep -v '^\$'
    [ -n "$vars" ] && make -s --no-print-directory BUILD="$BUILD" \
        --eval "check-packages-vars: ; @printf '%s\n' $(for v in $vars; do printf '$(%s) ' "$v"; done)" check-packages-vars
} >"$T/makeshell.txt" 2>/dev/null

# compile groups: key = the command without its sources, objects and dependency options;
# link kinds: key = the command's options and absolute paths (one representative each)
awk -v T="$T" '
function isc(w) { sub(/.*\//, "", w); return w ~ /^([A-Za-z0-9_.+-]+-)?(gcc|cc|clang)(-[0-9.]+)?$/ }
{
    if (!isc($1)) next
    key = $1; lk = $1; srcs = ""; comp = 0; stub = 0; rep = $1
    for (i = 2; i <= NF; i++) {
        w = $i
        if (w == "-c") { comp = 1; continue }
        if (w == "-o" || w == "-MF" || w == "-MT" || w == "-MQ") { i++; if (w == "-o") rep = rep " -o " T "/link.out"; continue }
        if (w ~ /^-Wl,-Map=/) { rep = rep " -Wl,-Map=" T "/link.map"; continue }
        if (w ~ /\.(c|S|s)$/ && w !~ /^-/) { srcs = srcs " " w; ext = w; sub(/.*\./, "", ext); if (!stub++) rep = rep " " T ($0 ~ /-fsanitize=fuzzer/ ? "/stub_fuzz.c" : "/stub.c"); continue }
        rep = rep " " w
        if (w ~ /^-/ || w ~ /^\//) lk = lk " " w
        if (w == "-MMD" || w == "-MP" || w == "-MD" || w ~ /^-Wl,/ || w ~ /^-l/ || w ~ /\.(o|a|so)$/ || w == "-shared") continue
        key = key " " w
    }
    gk = key " #" ext  # one group per command and source type
    if (srcs != "") { if (!(gk in seen)) { seen[gk] = ++ng; keys[ng] = key }; g = seen[gk]; gsrc[g] = gsrc[g] srcs }
    if (!comp && !(lk in lseen)) { lseen[lk] = 1; print rep > (T "/links.txt") }
}
END {
    for (g = 1; g <= ng; g++) {
        n = split(gsrc[g], s, " "); u = ""; delete dup
        for (j = 1; j <= n; j++) if (!(s[j] in dup)) { dup[s[j]] = 1; u = u " " s[j] }
        print keys[g] "\t" u > (T "/groups.txt")
    }
}' "$T/recipes.txt"
[ -s "$T/groups.txt" ] || fail "no compile command in the output of make -n"

# --- 2. the headers: each compile group preprocessed with -M -----------------------------------
# Per group, one translation unit of the system #include lines its sources reach through the
# tree's headers (tests/sysincludes.awk), preprocessed with the group's flags: -M lists every
# system header those pull in. A source whose includes that cannot follow (a conditional
# system include, a macro) is preprocessed on its own. $T/files.txt: path TAB what uses it
here=$(pwd)
ngroups=0
while IFS="$(printf '\t')" read -r cmd srcs; do
    ngroups=$((ngroups + 1))
    for s in $srcs; do
        [ -f "$s" ] || fail "$s (compiled by '${cmd%% *}') does not exist: build first (make test-build)"
    done
    set -- $srcs
    ext=${1##*.}; tu=$T/tu$ngroups.$ext
    what="$1"; [ $# -gt 1 ] && what="$1 and $(($# - 1)) more"
    incs=$(echo "$cmd" | awk '{ for (i = 1; i <= NF; i++) { if ($i == "-I" || $i == "-iquote") print $(i + 1); else if ($i ~ /^-I./) print substr($i, 3) } }' | tr '\n' ' ')
    awk -v incs="$incs" -v srcs="$srcs" -f tests/sysincludes.awk >"$T/inc.txt" || fail "tests/sysincludes.awk failed on $what"
    sed -n 's/^S\t//p' "$T/inc.txt" >"$tu"
    set -- $cmd
    cc=$1
    nf=$(grep -c '^F' "$T/inc.txt"); nfall=$((${nfall:-0} + nf))
    $cmd -w -M "$tu" >"$T/dep.out" 2>"$T/dep.err" || fail "'$cmd -M' on the system includes of $what failed: $(head -n 5 "$T/dep.err")"
    for s in $(sed -n 's/^F\t//p' "$T/inc.txt"); do
        $cmd -w -M "$s" >>"$T/dep.out" 2>"$T/dep.err" || fail "'$cmd -M $s' failed: $(head -n 5 "$T/dep.err")"
    done
    awk -v what="$cc -M $what" -v here="$here/" '{ for (i = 1; i <= NF; i++) { w = $i
            if (w ~ /^\// && w !~ /:$/ && index(w, here) != 1 && w !~ /^\/tmp\//) print w "\t" what } }' "$T/dep.out" >>"$T/files.txt"
    # the compiler's own programs (once per compiler)
    case " ${ccs_done:-} " in *" $cc "*) continue ;; esac
    ccs_done="${ccs_done:-} $cc"
    for p in cc1 as ld collect2 lto-wrapper; do
        pp=$($cc -print-prog-name=$p 2>/dev/null) || continue
        case $pp in /*) [ -e "$pp" ] && printf '%s\t%s\n' "$pp" "$cc -print-prog-name=$p" ;;
                    *) q=$(command -v "$pp" 2>/dev/null) && case $q in /*) printf '%s\t%s\n' "$q" "$cc -print-prog-name=$p" ;; esac ;; esac
    done >>"$T/files.txt"
done <"$T/groups.txt"
tm "-M over $ngroups groups (${nfall:-0} sources on their own)"

# --- 3. the libraries and start files: one link of each kind with -Wl,--trace --------------
# compile-and-link commands link a stub instead of their sources (a fuzzer's main is libFuzzer's)
printf 'int main(void) { return 0; }\n' >"$T/stub.c"
printf 'int LLVMFuzzerTestOneInput(const unsigned char *d, unsigned long n) { (void)d; (void)n; return 0; }\n' >"$T/stub_fuzz.c"
nlinks=0
while read -r cmd; do
    nlinks=$((nlinks + 1))
    # shellcheck disable=SC2086
    $cmd -Wl,--trace >"$T/trace.out" 2>&1 || fail "the link '$cmd -Wl,--trace' failed: $(tail -n 5 "$T/trace.out")"
    set -- $cmd
    awk -v cc="$1" '{ s = " " $0; while (match(s, /[ (]\/[^ ()]+/)) { p = substr(s, RSTART + 1, RLENGTH - 1); s = substr(s, RSTART + RLENGTH)
                          if (p !~ /^\/tmp\//) print p "\t" cc " link (-Wl,--trace)" } }' "$T/trace.out" >>"$T/files.txt"
done <"$T/links.txt"
tm "$nlinks links"

# --- 4. the programs the scripts and the recipes call ----------------------------------------
# $T/progs.txt: word TAB where TAB group (test | fresh | busybox); an "A" word (an assignment's
# value) counts only if it names an installed program
scan() { # file group label
    awk -v CODEW="$CODEW" -f tests/shwords.awk "$1" | awk -F '\t' -v f="$3" -v g="$2" '{ print $1 "\t" $2 "\t" f ":" $3 "\t" g }'
}
{
    for f in tests/*.sh tests/*/*.sh .ci/run; do
        [ -f "$f" ] || continue
        g=test
        [ "$f" = tests/fresh.sh ] && g=fresh
        head -n 1 "$f" | grep -q '^#!/bin/busybox' && g=busybox
        scan "$f" $g "$f"
    done
    scan "$T/recipes.txt" test "recipe (make -n)"
    while read -r c; do [ -n "$c" ] && printf 'C\t%s\t%s\ttest\n' "$c" "\$(shell) in the makefiles"; done <"$T/makeshell.txt"
} >"$T/words.txt"
BUILTINS=". : [ alias bg break cd command continue echo eval exec exit export false fc fg getopts hash jobs kill local printf pwd read readonly return set shift test times trap true type ulimit umask unalias unset wait"
# absolute paths under the system's directories -> $T/paths.txt; the words that may be programs
# (not builtins, not the scripts' functions, not paths in the tree), once per word and group
awk -F '\t' -v b="$BUILTINS" -v T="$T" '
    BEGIN { n = split(b, a, " "); for (i = 1; i <= n; i++) bi[a[i]] = 1 }
    NR == FNR { if ($1 == "F") fn[$2] = 1; next }
    $1 == "P" { if ($2 ~ /^\/(usr|bin|sbin|lib|lib64|opt)\//) print $2 "\t" $3 "\t" $4 > (T "/pathwords.txt"); next }
    ($1 == "C" || $1 == "A") && !($2 in bi) && !($2 in fn) && $2 !~ /\// && !(($1, $2, $4) in seen) { seen[$1, $2, $4] = 1; print }
' "$T/words.txt" "$T/words.txt" >"$T/cand.txt"
: >"$T/paths.txt"
[ -f "$T/pathwords.txt" ] && while IFS="$(printf '\t')" read -r p where group; do
    [ -f "$p" ] && printf '%s\t%s\t%s\n' "$p" "named at $where" "$group" >>"$T/paths.txt"
done <"$T/pathwords.txt"
bb_applets=$(busybox --list 2>/dev/null)
fresh_installed=yes
for q in $(sh tests/deps.sh --list-fresh); do
    dpkg-query -W -f='${Status}' "$q" 2>/dev/null | grep -q "install ok installed" || fresh_installed=no
done
missing=""
: >"$T/progs.txt"
while IFS="$(printf '\t')" read -r kind word where group; do
    if [ "$group" = busybox ]; then
        echo "$bb_applets" | grep -qx -- "$word" || [ "$kind" = A ] ||
            missing="$missing
  '$word' ($where) is no busybox applet (the guest's /init runs busybox only)"
        continue
    fi
    p=$(command -v -- "$word" 2>/dev/null)
    case $p in
        /*) printf '%s\t%s\t%s\n' "$p" "$word, called at $where" "$group" >>"$T/progs.txt" ;;
        *) [ "$kind" = A ] && continue
           # make test-fresh installs its own packages (tests/deps.sh --fresh) before it runs them
           [ "$group" = fresh ] && [ $fresh_installed = no ] && continue
           missing="$missing
  '$word' ($where) is not installed here: add its package to tests/deps.sh" ;;
    esac
done <"$T/cand.txt"
[ -z "$missing" ] || fail "programs the scripts call:$missing"
tm "programs"

# --- 5. files -> packages ---------------------------------------------------------------------
{ awk -F '\t' '{ print $1 "\t" $2 "\ttest" }' "$T/files.txt"; cat "$T/progs.txt" "$T/paths.txt"; } |
    sort -u -t "$(printf '\t')" -k1,1 -k3,3 >"$T/used.txt"
cut -f1 "$T/used.txt" | sort -u >"$T/upaths.txt"
# Two forms of each path: as named (lexically normalised: the symlink a compiler or PATH found)
# and canonical (the file it leads to); each with /usr added or taken away (merged /usr: dpkg
# knows a file by the path its package ships). Every form some package owns must be owned by
# a package of the closure: the symlink libnlopt.so (libnlopt-dev) as well as the library
# behind it (libnlopt0); /usr/bin/awk, a link no package owns, by the owner of mawk.
cut -f1 "$T/used.txt" | sort -u | xargs realpath -m -s -- >"$T/lex.txt"
cut -f1 "$T/used.txt" | sort -u | xargs realpath -m -- >"$T/canon.txt"
paste "$T/upaths.txt" "$T/lex.txt" "$T/canon.txt" | awk -F '\t' '
    function v(p, o, f) { print o "\t" f "\t" p; if (p ~ /^\/usr\/(bin|sbin|lib|lib64)\//) print o "\t" f "\t" substr(p, 5)
                          else if (p ~ /^\/(bin|sbin|lib|lib64)\//) print o "\t" f "\t/usr" p }
    { v($2, $1, "named"); v($3, $1, "canonical") }' | sort -u >"$T/variants.txt"
cut -f3 "$T/variants.txt" | sort -u | xargs dpkg -S 2>/dev/null | grep -v '^diversion by' |
    awk '{ i = index($0, ": /"); if (!i) next; pk = substr($0, 1, i - 1); p = substr($0, i + 2)
           n = split(pk, a, ", "); for (j = 1; j <= n; j++) { sub(/:.*/, "", a[j]); print p "\t" a[j] } }' | sort -u >"$T/owners.txt"
# path TAB form TAB its owners (space-separated), for each form that has an owner
awk -F '\t' 'NR == FNR { own[$1] = own[$1] " " $2; next }
    ($3 in own) { n = split(own[$3], a, " "); for (j = 1; j <= n; j++) if (!(($1, $2, a[j]) in got)) {
                      got[$1, $2, a[j]] = 1; all[$1 "\t" $2] = all[$1 "\t" $2] " " a[j] } }
    END { for (k in all) print k "\t" all[k] }' "$T/owners.txt" "$T/variants.txt" | sort >"$T/path_pkgs.txt"
orphans=$(awk -F '\t' 'NR == FNR { has[$1] = 1; next } !($1 in has) { print "  " $1 " (" $2 ")" }' "$T/path_pkgs.txt" "$T/used.txt")
[ -z "$orphans" ] || fail "these files belong to no Debian package (installed by hand? from pip, a tarball?):
$orphans"

tm "owners"
# --- 6. the closure and the verdict -------------------------------------------------------------
base=$(dpkg-query -W -f='${Package} ${Essential} ${Priority}\n' | awk '$2 == "yes" || $3 == "required" { print $1 }' | tr '\n' ' ')
# the dependency graph of every root at once; closure() walks it from a given set of roots
fresh_list=$(sh tests/deps.sh --list-fresh)
list=$(sh tests/deps.sh --list) || fail "tests/deps.sh --list failed"
apt-cache depends --recurse --no-recommends --no-suggests --no-conflicts --no-breaks --no-replaces --no-enhances \
    $list $fresh_list build-essential git apt $base >"$T/graph.txt" 2>"$T/graph.err" || fail "apt-cache depends failed: $(tail -n 3 "$T/graph.err")"
closure() { # packages... -> their closure, one per line (first alternative of an or-group; a virtual package: all its providers)
    awk -v roots="$*" '
        /^[^ ]/ { cur = $1; gsub(/[<>]/, "", cur); inor = 0; last = ""; next }
        /^ [ |][A-Za-z]*Depends: / { alt = $2; gsub(/[<>]/, "", alt); last = ""
            if (!inor) { ng[cur]++; dep[cur, ng[cur]] = alt; if ($2 ~ /^</) last = alt }
            inor = (substr($0, 2, 1) == "|"); next }
        /^    [^ ]/ { if (last != "") prov[last] = prov[last] " " $1; next }
        END { n = split(roots, q, " "); for (i = 1; i <= n; i++) { if (!(q[i] in in_c)) { in_c[q[i]] = 1; todo[++t] = q[i] } }
              for (h = 1; h <= t; h++) { p = todo[h]
                  for (k = 1; k <= ng[p]; k++) { a = dep[p, k]; m = split(a " " prov[a], c, " ")
                      for (j = 1; j <= m; j++) if (!(c[j] in in_c)) { in_c[c[j]] = 1; todo[++t] = c[j] } } }
              for (p in in_c) print p }' "$T/graph.txt"
}
verdict() { # list -> prints the used files outside the closure of list + fresh extra, one per line
    closure $1 build-essential git apt $base | sort -u >"$T/closure.txt"
    closure $1 $fresh_list build-essential git apt $base | sort -u >"$T/closure_fresh.txt"
    awk -F '\t' -v T="$T" '
        FILENAME == T "/closure.txt" { c[$1] = 1; next }
        FILENAME == T "/closure_fresh.txt" { cf[$1] = 1; next }
        FILENAME == T "/path_pkgs.txt" { nf[$1]++; form[$1, nf[$1]] = $2; pk[$1, nf[$1]] = $3; next }
        { msg = ""; delete said
          for (f = 1; f <= nf[$1]; f++) { n = split(pk[$1, f], a, " "); ok = 0
              for (j = 1; j <= n; j++) if (($3 == "fresh" && (a[j] in cf)) || ($3 != "fresh" && (a[j] in c))) ok = 1
              if (!ok) for (j = 1; j <= n; j++) if (!(a[j] in said)) { said[a[j]] = 1; msg = msg " " a[j] } }
          if (msg != "") print "  " $1 " (" $2 ") is from" msg }' \
        "$T/closure.txt" "$T/closure_fresh.txt" "$T/path_pkgs.txt" "$T/used.txt"
}
bad=$(verdict "$list")
[ -z "$bad" ] || fail "these files come from packages that tests/deps.sh does not bring (add them to its list):
$bad"
nclosure=$(wc -l <"$T/closure.txt")
tm "verdict"

# --- 7. self-test: a forgotten package must fail here -----------------------------------------
for drop in libnewlib-arm-none-eabi:math.h libxml2-utils:xmllint; do
    pkg=${drop%%:*}; want=${drop#*:}
    bad=$(verdict "$(echo "$list" | tr ' ' '\n' | grep -vx "$pkg" | tr '\n' ' ')")
    echo "$bad" | grep -q "$want" ||
        fail "with $pkg left out of the list the check does not fail on $want (it said: ${bad:-nothing})"
done

nfiles=$(cut -f1 "$T/used.txt" | sort -u | wc -l)
nprogs=$(cut -f1 "$T/progs.txt" | sort -u | wc -l)
npkgs=$(cut -f3 "$T/path_pkgs.txt" | tr ' ' '\n' | grep -v '^$' | sort -u | wc -l)
echo "check_packages: $nfiles files from outside the repository ($ngroups compile groups rerun with -M, $nlinks link kinds traced, $nprogs programs the scripts call) belong to $npkgs packages, all in the closure of tests/deps.sh + build-essential + git + apt + the required set ($nclosure packages)"
echo "check_packages: self-test: without libnewlib-arm-none-eabi it fails on math.h, without libxml2-utils on xmllint ($(( $(date +%s) - start )) s)"
