# shwords.awk - the command words, absolute paths and function names of a POSIX shell script (for tests/check_packages.sh)
# SPDX-License-Identifier: MIT
#
# usage: awk -v CODEW="eval trap check" -f tests/shwords.awk FILE
# Prints one line per finding, tab-separated: "C word line" (a word in command position, or
# the name `command -v` looks up), "A word line" (the plain value of an assignment, qemu=NAME:
# perhaps a program called through the variable), "P /path line" (an absolute path as a word)
# and "F name line" (a function definition).
# A small lexer, not a shell: quoting, $( ), backquotes, $(( )), ${ }, comments, here-documents,
# redirections, case patterns, for-lists, prefix assignments and wrappers (env, timeout, stdbuf,
# chroot, setpriv, ...: the word after their options is a command). Words made by expansion
# ($x, "...") are not reported. Text in single quotes is data, except as the argument of a
# command named in CODEW (or after `sh -c`): there it is scanned as shell code. Double-quoted
# text is data except its $( ) and backquotes. Here-document bodies are data.
BEGIN {
    RS = "\001"
    split("if then else elif fi do done while until { } ! [[ ]] esac in", k, " ")
    for (i in k) KW[k[i]] = 1
    split("fi done esac } ]]", k, " ")
    for (i in k) KWEND[k[i]] = 1
    # wrapper -> how many non-option words it takes before the command
    WRAP["exec"] = 0; WRAP["command"] = 0; WRAP["nohup"] = 0; WRAP["time"] = 0; WRAP["nice"] = 0
    WRAP["timeout"] = 1; WRAP["stdbuf"] = 0; WRAP["env"] = 0; WRAP["xargs"] = 0; WRAP["setpriv"] = 0
    WRAP["chroot"] = 1; WRAP["sudo"] = 0
    split("sh bash dash busybox", k, " ")
    for (i in k) SH[k[i]] = 1
    n = split(CODEW, k, " ")
    for (i = 1; i <= n; i++) CW[k[i]] = 1
}
function push(t) { # the word in progress waits in the enclosing context
    sw[d] = w; swq[d] = wq; swl[d] = wline
    d++; ctype[d] = t; cmdpos[d] = (t != "D" && t != "A"); curcmd[d] = ""; prevw[d] = ""
    casest[d] = 0; nocmd[d] = 0; wrap[d] = ""; wrapn[d] = 0; redir[d] = 0; adepth[d] = 0
    w = ""; wq = 0; wdyn = 0
}
# leave a context: the enclosing word goes on, now an expansion
function pop() { d--; w = sw[d] "x"; wq = 1; wdyn = 1; wline = swl[d] }
function out(kind, x) { printf "%s\t%s\t%d\n", kind, x, wline }
function endword(   x, dy) {
    if (w == "" && !wq) return
    x = w; dy = wdyn; w = ""; wq = 0; wdyn = 0
    handle(x, dy)
}
function handle(x, dy) {
    if (redir[d]) { redir[d] = 0; if (!dy && x ~ /^\//) out("P", x); return }
    if (casest[d] == 1) { if (x == "in") casest[d] = 2; return }
    if (casest[d] == 2) { if (x == "esac") { casest[d] = 0; cmdpos[d] = 0 }; return }
    if (nocmd[d]) return
    if (cmdpos[d] && !dy && x == "case") { casest[d] = 1; cmdpos[d] = 0; return }
    if (cmdpos[d] && !dy && x == "for") { nocmd[d] = 1; cmdpos[d] = 0; return }
    if (cmdpos[d]) {
        if (!dy && (x in KW)) { cmdpos[d] = !(x in KWEND); if (x == "esac") casest[d] = 0; return }
        if (x ~ /^[A-Za-z_][A-Za-z0-9_]*=/) { assigned(x, dy); return }
        if (wrap[d] == "lookup") { if (x ~ /^-/) return; wrap[d] = ""; cmdpos[d] = 0; if (!dy) out("C", x); return }
        if (wrap[d] != "") {
            if (x ~ /^-/) {
                if (wrap[d] == "command" && (x == "-v" || x == "-V")) wrap[d] = "lookup"
                return
            }
            if (wrap[d] == "env" && x ~ /=/) return
            if (wrapn[d] > 0 || x ~ /^[0-9.]+[smhd]?$/) { if (wrapn[d] > 0) wrapn[d]--; if (!dy && x ~ /^\//) out("P", x); return }
            wrap[d] = ""
        }
        curcmd[d] = dy ? "$" : x; prevw[d] = x
        if (dy) { cmdpos[d] = 0; return }
        out("C", x)
        if (x ~ /^\//) out("P", x)
        if (x in WRAP) { wrap[d] = x; wrapn[d] = WRAP[x]; return }
        cmdpos[d] = 0
        return
    }
    prevw[d] = x
    if (!dy && x ~ /^\//) out("P", x)
}
function assigned(x, dy,   v) {
    v = x; sub(/^[A-Za-z_][A-Za-z0-9_]*=/, "", v)
    if (!dy && v ~ /^[A-Za-z0-9_][A-Za-z0-9_.+-]*$/) out("A", v)
}
function newline() {
    if (hd_pending) { skip_heredoc(); return }
    if (casest[d] == 2) return
    nocmd[d] = 0; cmdpos[d] = 1; wrap[d] = ""; redir[d] = 0
}
function skip_heredoc(   j, ln) {
    hd_pending = 0
    while (i < L) {
        j = index(substr(s, i + 1), "\n")
        if (j == 0) { i = L; return }
        ln = substr(s, i + 1, j - 1); i += j; line++
        if (hd_tabs) sub(/^\t+/, "", ln)
        if (ln == hd_delim) break
    }
    cmdpos[d] = 1
}
{
    s = $0; L = length(s); line = 1; d = 0; push("N"); hd_pending = 0
    if (L > 0 && substr(s, L, 1) != "\n") { s = s "\n"; L++ }
    for (i = 1; i <= L; i++) {
        c = substr(s, i, 1); t = ctype[d]
        if (w == "" && !wq) wline = line
        if (t == "A") { # $(( ... )): no command words, but $( ) may open one
            if (c == "\n") line++
            else if (c == "$" && substr(s, i + 1, 1) == "(" && substr(s, i + 2, 1) != "(") { i++; push("S") }
            else if (c == "(") adepth[d]++
            else if (c == ")") { if (adepth[d] > 0) adepth[d]--; else { i++; pop() } }
            continue
        }
        if (t == "D") {
            if (c == "\n") line++
            else if (c == "\\") { if (substr(s, i + 1, 1) == "\n") line++; i++ }
            else if (c == "\"") pop()
            else if (c == "`") push("B")
            else if (c == "$" && substr(s, i + 1, 1) == "(") {
                if (substr(s, i + 2, 1) == "(") { i += 2; push("A") } else { i++; push("S") }
            }
            continue
        }
        # shell code: N (top), S ($( )), P (( )), B (backquotes), Q (code in single quotes)
        if (c == "\n") { endword(); line++; newline(); continue }
        if (c == " " || c == "\t") { endword(); continue }
        if (c == "\\") {
            if (substr(s, i + 1, 1) == "\n") { i++; line++; continue }
            w = w substr(s, i + 1, 1); wq = 1; i++; continue
        }
        if (c == "#" && w == "" && !wq) {
            j = index(substr(s, i), "\n"); i += j - 2; continue
        }
        if (c == "'") {
            if (t == "Q") { endword(); pop(); continue }
            if (w == "" && !wq && !cmdpos[d] && ((curcmd[d] in CW) || ((curcmd[d] in SH) && prevw[d] == "-c"))) { push("Q"); continue }
            j = index(substr(s, i + 1), "'")
            if (j == 0) j = L - i
            seg = substr(s, i + 1, j - 1); gsub(/[^\n]/, "", seg); line += length(seg)
            i += j; wq = 1; wdyn = 1; w = w "q"; continue
        }
        if (c == "\"") { push("D"); continue }
        if (c == "`") { if (t == "B") { endword(); pop() } else push("B"); continue }
        if (c == "$") {
            c2 = substr(s, i + 1, 1)
            if (c2 == "(") { if (substr(s, i + 2, 1) == "(") { i += 2; push("A") } else { i++; push("S") }; continue }
            if (c2 == "{") { j = index(substr(s, i), "}"); i += j - 1 }
            w = w "$"; wdyn = 1; continue
        }
        if (c == "(") {
            if (w ~ /^[A-Za-z_][A-Za-z0-9_]*$/ && substr(s, i + 1, 1) == ")") {
                wline = line; out("F", w); w = ""; wq = 0; i++; cmdpos[d] = 1; continue
            }
            endword()
            if (casest[d] == 2) continue
            push("P"); continue
        }
        if (c == ")") {
            endword()
            if (casest[d] == 2) { casest[d] = 3; cmdpos[d] = 1; continue }
            if (t == "S") { pop(); continue }
            if (t == "P") { d--; w = sw[d]; wq = swq[d]; cmdpos[d] = 0; continue }
            continue
        }
        if (c == ";") {
            endword()
            if (substr(s, i + 1, 1) == ";") { i++; if (casest[d] == 3) casest[d] = 2; continue }
            nocmd[d] = 0; cmdpos[d] = 1; wrap[d] = ""; continue
        }
        if (c == "&" || c == "|") {
            endword()
            if (c == "|" && casest[d] == 2) continue
            if (substr(s, i + 1, 1) == c) i++
            cmdpos[d] = 1; wrap[d] = ""; continue
        }
        if (c == "<" || c == ">") {
            if (w ~ /^[0-9]+$/ && !wq) w = ""
            endword()
            if (c == "<" && substr(s, i + 1, 1) == "<") {
                if (substr(s, i + 2, 1) == "<") { i += 2; redir[d] = 1; continue }
                i++; hd_tabs = 0
                if (substr(s, i + 1, 1) == "-") { i++; hd_tabs = 1 }
                while (substr(s, i + 1, 1) == " ") i++
                hd_delim = ""
                while (i < L && substr(s, i + 1, 1) !~ /[ \t\n;&|<>)]/) { ch = substr(s, i + 1, 1); if (ch != "'" && ch != "\"" && ch != "\\") hd_delim = hd_delim ch; i++ }
                hd_pending = 1; continue
            }
            while (substr(s, i + 1, 1) ~ /[>&|]/) i++
            redir[d] = 1; continue
        }
        if (c ~ /[*?\[]/) wdyn = 1
        w = w c
    }
    endword()
}
