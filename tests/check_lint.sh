#!/bin/sh
# check_lint.sh - `make lint`: cppcheck and clang-tidy find nothing in the tree, and each does fail on a planted defect
set -u
BUILD=${BUILD:-build}
for t in cppcheck clang-tidy; do
    command -v $t >/dev/null 2>&1 || { echo "check_lint: $t not installed (tests/deps.sh)"; exit 1; }
done
fail() { echo "check_lint: FAIL: $*"; exit 1; }
# self-test first: a file with an out-of-bounds read (cppcheck) and a copy without its NUL (clang-tidy)
D=$BUILD/lint-selftest
mkdir -p "$D" || exit 1
trap 'rm -rf "$D"' EXIT
cat >"$D/bad.c" <<'EOC'
/* bad.c - planted defects for tests/check_lint.sh */
#include <string.h>
int lint_bad_index(void) { int a[2] = {1, 2}; return a[2]; }
void lint_bad_copy(char *d, const char *s) { memcpy(d, s, strlen(s)); }
EOC
make -s --no-print-directory BUILD="$BUILD" LINT_HOST_SRCS="$D/bad.c" lint >"$D/cpp.log" 2>&1 &&
    fail "make lint passes a file with an out-of-bounds read"
grep -q 'arrayIndexOutOfBounds' "$D/cpp.log" || { cat "$D/cpp.log"; fail "cppcheck did not name the out-of-bounds read"; }
clang-tidy --quiet "$D/bad.c" -- -std=c11 >"$D/tidy.log" 2>&1 && fail "clang-tidy passes a copy without its NUL"
grep -q 'bugprone-not-null-terminated-result' "$D/tidy.log" || { cat "$D/tidy.log"; fail "clang-tidy did not name the missing NUL"; }
rm -rf "$D"
make -s --no-print-directory BUILD="$BUILD" lint >"$BUILD/lint.log" 2>&1 || { tail -n 40 "$BUILD/lint.log"; fail "make lint (whole log: $BUILD/lint.log)"; }
tail -n 1 "$BUILD/lint.log"
echo "check_lint: self-test: cppcheck names arrayIndexOutOfBounds, clang-tidy bugprone-not-null-terminated-result in a planted file"
