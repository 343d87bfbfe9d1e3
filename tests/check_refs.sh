#!/bin/sh
# check_refs.sh - the repository stands alone: no tracked file refers to a path outside it, and every relative Markdown link of README.md and docs/ resolves inside it
#
# Fails (exit 1), naming file and line, on:
#  1. the names of notes files that live outside the repository (the facts the project takes
#     from them are stated in docs/model.md, docs/can.md and docs/mcu-emulation.md);
#  2. an absolute filesystem path not on the allow-list below, or a home directory (a tilde path,
#     the HOME variable);
#  3. a `../` path that leaves the repository (resolved from the file's directory; one that does
#     not exist there must not leave the repository from the root either: a sibling of the checkout);
#  4. a relative Markdown link in README.md or docs/*.md whose file (or `#anchor` heading) does
#     not exist, and a mention of docs/<name>.md anywhere that names no file.
# Files: `git ls-files` (without git: every file outside build/ and .git).
set -u
cd "$(dirname "$0")/.." || exit 2
tmp=$(mktemp -d) || exit 2
trap 'rm -rf "$tmp"' EXIT

if git ls-files >"$tmp/all" 2>/dev/null && [ -s "$tmp/all" ]; then :; else
    find . -type f ! -path './build/*' ! -path './.git/*' | sed 's|^\./||' | sort >"$tmp/all"
fi
# text files only (grep -I skips binary ones); names never contain blanks here
while IFS= read -r f; do [ -f "$f" ] && echo "$f"; done <"$tmp/all" | xargs grep -lI '' >"$tmp/files" 2>/dev/null
nfiles=$(wc -l <"$tmp/files")
: >"$tmp/bad"

# 1. names of the outside notes (written with a bracket so that this file does not match itself)
NOTES='model-note[s]|can-motor-protoco[l]|mcu-build-and-emulatio[n]|vcan-in-a-v[m]\.md|three-link-biped-mode[l]\.txt|robustness-and-operation-note[s]|style-ancho[r]s\.md|shared/doc[s]|shared/see[d]'
xargs grep -nIiE "$NOTES" <"$tmp/files" 2>/dev/null \
    | sed 's/^\([^:]*:[0-9]*\):.*/\1: names a notes file outside the repository/' >>"$tmp/bad"

# 2. absolute paths. A candidate is a slash and a name after the start of the line, a blank or one of
# ` ' " ( = , [ ! | > : ;  (not after a letter, digit, `<`, `.`, `/`, `$`, so units (m/s), HTML
# closing tags (</g>), URLs (the // of https://) and "$VAR"/x are not paths). A single
# component (/s, /max, /class in awk patterns and formulas) counts only if it is a typical home
# of files outside a project (ROOTS). An awk pattern after `~` is not a path.
# The allow-list, each entry "token regex<TAB>file regex<TAB>why":
cat >"$tmp/allow" <<'EOF'
^/dev/	.	device nodes (/dev/null, /dev/stderr, /dev/shm, /dev/urandom, /dev/kvm): the kernel's, on every Linux machine
^/(proc|sys)/	.	kernel interfaces, not files of another project
^/(usr|bin|sbin|lib|etc)/	.	the operating system's installation: interpreters (#!/bin/sh, /usr/bin/env), tools, system files
^/tmp/	^(.*\.(sh|c|h|mk)|Makefile|\.ci/.*)$	scratch files of scripts and tests (mktemp templates); never in the docs
^/nonexistent	^tests/	paths that must not exist: the tests provoke the error messages with them
^/(host|mods|init|bin|dev|proc|sys)(/|$)	^tests/vcan/	paths inside the vcan test guest (its initramfs; the host's root mounted at /host), not on the machine that runs the tests
^/DISCARD/$	^linker/.*\.ld$	GNU ld's output section for discarded input, not a path
^/root(/biped)?$	^tests/fresh\.sh$	paths inside the bootstrapped fresh root (its root user's home and the clone there), not on the machine that runs the tests
^/build/$	^\.gitignore$	gitignore syntax: build/ at the repository root
^/root(/biped)?$	^tests/fresh\.sh$	the home and the clone inside the fresh Debian root fresh.sh makes (chroot), not this machine's
EOF
ROOTS='work|home|root|mnt|media|opt|srv|scratch|Users|data|shared|net|nfs|var'
xargs awk -v roots="^(${ROOTS})$" -v allowf="$tmp/allow" -v sq="'" '
    BEGIN { while ((getline l < allowf) > 0) { split(l, a, "\t"); na++; tok[na] = a[1]; fil[na] = a[2] }
            before = " \t`" sq "\"(=,[!|>:;"; opener = " \t(=,[" }
    FNR == 1 { file = FILENAME }
    {
        line = $0; off = 0
        while (match(line, /\/[A-Za-z_][A-Za-z0-9_.+-]*(\/[A-Za-z0-9_.+*-]*)*/)) {
            t = substr(line, RSTART, RLENGTH); pos = off + RSTART
            pc = (pos > 1) ? substr($0, pos - 1, 1) : ""; ppc = (pos > 2) ? substr($0, pos - 2, 1) : ""
            off += RSTART + RLENGTH - 1; line = substr(line, RSTART + RLENGTH)
            if (pc != "" && index(before, pc) == 0) continue
            if ((pc == "\"" || pc == sq) && ppc != "" && index(opener, ppc) == 0) continue  # a closing quote
            pre = substr($0, 1, pos - 1); sub(/[ \t]+$/, "", pre)
            if (pre ~ /~$/) continue                                                       # awk: x ~ /re/
            n = split(t, seg, "/")
            if (n == 2) { if (seg[2] !~ roots) continue }
            ok = 0
            for (i = 1; i <= na; i++) if (t ~ tok[i] && file ~ fil[i]) { ok = 1; break }
            if (!ok) printf "%s:%d: absolute path %s outside the repository (not on the allow-list of tests/check_refs.sh)\n", file, FNR, t
        }
    }' <"$tmp/files" >>"$tmp/bad"

# a home directory is outside the repository whatever follows it: a tilde path, the HOME variable
xargs grep -nIE "(^|[[:space:]\`'\"(=])~/[A-Za-z0-9_.-]|\\\$\{?HOM[E]" <"$tmp/files" 2>/dev/null \
    | sed 's/^\([^:]*:[0-9]*\):.*/\1: refers to a home directory/' >>"$tmp/bad"

# 3. ../ paths: print "file line token from-dir-path-or-ESC root-escapes(0/1)", then test existence
xargs awk '
    function norm(base, rel,   parts, n, i, st, d, out) {  # base: a directory relative to the root ("" = root)
        d = 0
        if (base != "") { n = split(base, parts, "/"); for (i = 1; i <= n; i++) st[++d] = parts[i] }
        n = split(rel, parts, "/")
        for (i = 1; i <= n; i++) {
            if (parts[i] == "" || parts[i] == ".") continue
            if (parts[i] == "..") { if (d == 0) return "ESC"; d--; continue }
            st[++d] = parts[i]
        }
        out = ""; for (i = 1; i <= d; i++) out = out (i > 1 ? "/" : "") st[i]
        return (out == "") ? "." : out
    }
    FNR == 1 { file = FILENAME; dir = file; if (!sub(/\/[^\/]*$/, "", dir)) dir = "" }
    {
        line = $0; off = 0
        while (match(line, /(\.\.\/)+[A-Za-z0-9_.*-][A-Za-z0-9_.\/*-]*/)) {
            t = substr(line, RSTART, RLENGTH); pos = off + RSTART
            pc = (pos > 1) ? substr($0, pos - 1, 1) : ""
            off += RSTART + RLENGTH - 1; line = substr(line, RSTART + RLENGTH)
            if (pc ~ /[A-Za-z0-9_.\/$})-]/) continue   # part of a longer path or of $VAR/../x
            sub(/[.,:;]+$/, "", t)
            printf "%s %d %s %s %d\n", file, FNR, t, norm(dir, t), (norm("", t) == "ESC")
        }
    }' <"$tmp/files" >"$tmp/dotdot"
while read -r f n t p esc; do
    case $t in *'*'*) [ "$p" = ESC ] && echo "$f:$n: $t leaves the repository" >>"$tmp/bad"; continue ;; esac
    if [ "$p" = ESC ]; then echo "$f:$n: $t leaves the repository" >>"$tmp/bad"
    elif [ ! -e "$p" ] && [ "$esc" = 1 ]; then echo "$f:$n: $t is no file of the repository (from the root it leaves it)" >>"$tmp/bad"
    fi
done <"$tmp/dotdot"

# 4. Markdown links of README.md and docs/*.md, and mentions of docs/<name>.md anywhere
slug() { # GitHub's heading anchors: lower case, ASCII punctuation but - and _ dropped, blanks to -
    sed -e 's/^#* *//' -e 's/[[:space:]]*$//' | tr 'A-Z' 'a-z' | sed -e 's/[]!"#$%&'\''()*+,./:;<=>?@[\\^`{|}~]//g' -e 's/ /-/g'
}
nlinks=0
for md in README.md docs/*.md; do
    [ -f "$md" ] || continue
    d=$(dirname "$md")
    # [text](target) outside code spans; targets up to a blank or ")"
    sed -e 's/`[^`]*`//g' "$md" | grep -noE '\]\([^) ]+\)' | sed 's/^\([0-9]*\):](\(.*\))$/\1 \2/' >"$tmp/links"
    while read -r n target; do
        nlinks=$((nlinks + 1))
        case $target in [a-zA-Z]*:*) continue ;; esac     # https:, mailto:
        path=${target%%#*}; anchor=""
        case $target in *'#'*) anchor=${target#*#} ;; esac
        if [ -z "$path" ]; then file=$md; else file="$d/$path"; fi
        p=$(echo "$d $path" | awk '{ n = split($1 "/" $2, s, "/"); d = 0
            for (i = 1; i <= n; i++) { if (s[i] == "" || s[i] == ".") continue
                if (s[i] == "..") { if (d == 0) { print "ESC"; exit } d--; continue } st[++d] = s[i] }
            o = "."; for (i = 1; i <= d; i++) o = o "/" st[i]; print o }')
        if [ "$p" = ESC ]; then echo "$md:$n: link $target leaves the repository" >>"$tmp/bad"; continue; fi
        if [ ! -e "$file" ]; then echo "$md:$n: link $target: no such file $file" >>"$tmp/bad"; continue; fi
        if [ -n "$anchor" ] && [ -f "$file" ]; then
            case $file in *.md)
                grep -E '^#{1,6} ' "$file" | slug | grep -qxF "$anchor" \
                    || echo "$md:$n: link $target: $file has no heading with the anchor #$anchor" >>"$tmp/bad" ;;
            esac
        fi
    done <"$tmp/links"
done
xargs grep -noE 'docs/[A-Za-z0-9_.-]+\.md' <"$tmp/files" 2>/dev/null | while IFS=: read -r f n m; do
    [ -f "$m" ] || echo "$f:$n: mentions $m, which does not exist" >>"$tmp/bad"
done

if [ -s "$tmp/bad" ]; then
    sort -u "$tmp/bad"
    echo "check_refs: $(sort -u "$tmp/bad" | wc -l) reference(s) outside the repository or to nothing ($nfiles files)"
    exit 1
fi
echo "check_refs: $nfiles tracked text files refer to nothing outside the repository; $nlinks Markdown links in README.md and docs/ resolve"
exit 0
