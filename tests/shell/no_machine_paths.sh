#!/usr/bin/env bash
# Tracked text names no absolute path of a build machine: its work tree, its temporary folders or
# a home directory. Such a path means nothing in a clone (a document that cites one is not
# self-contained; code that uses one works on one machine only).
#
# The rule. In every tracked text file (`git ls-files`; binary files skipped by grep -I), outside
# the test data listed in EXCLUDE, a line fails when it contains an absolute path, i.e. one
# that starts the line or follows a character that cannot be part of a name or a variable (not
# a letter, digit, `_ . ~ $ } / -`; `file:` URIs count as absolute), of the form
#   /work/...                     a build machine's work tree
#   /root, /root/...              root's home
#   /home/<name>..., /Users/<name>...   a user's home (a `<placeholder>` is fine)
#   /tmp/<name>..., /var/tmp/<name>...  a file in a temporary folder
# These are fine and not reported:
#   - a bare temporary folder: `/tmp`, `${TMPDIR:-/tmp}`, `mktemp -d`, `std::env::temp_dir()`,
#     `$TMPDIR/...`, `$HOME/...`, `~/...` (relative to what the user's machine has);
#   - a placeholder or variable after the folder: `/tmp/<dir>`, `/tmp/$name`, `/tmp/${name}`
#     (a format string such as `/tmp/{}` is reported: use std::env::temp_dir());
#   - a mktemp template: `/tmp/sahc.XXXXXX` (a component with XXX);
#   - the example paths in ALLOW (file, then an extended regex of the allowed text, each with
#     its reason).
# The rule itself is checked first against lines that must and must not be reported (self-test).
# Exit 0: clean; 1: a path found (each printed as file:line: text) or the self-test failed.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."

# Test data: inputs kept byte for byte (fuzz regressions and dictionaries, parser fixtures).
EXCLUDE='^(fuzz/regressions/|fuzz/dicts/|orchestrator/tests/fixtures/|tests/shell/no_machine_paths\.sh$)'
# file<TAB>regex: example paths that are test vectors, never touched on disk: file-URI parsing,
# and an absolute sweep output that the sweep reader must refuse (and its row in the doc).
ALLOW=$'fmi2_export/src/uri.rs\t/tmp/(a%20b|a b|dir with %)/
orchestrator/tests/untrusted_inputs.rs\t/tmp/x\\.csv
docs/HARDENING.md\t/tmp/x\\.csv'

B='(^|[^A-Za-z0-9_.~$}/-]|file:/*)' # what may precede an absolute path
BAD="$B(/work/|/root([^A-Za-z0-9_.-]|$)|/(home|Users)/[A-Za-z0-9_]|(/var)?/tmp/[^[:space:]])"
# allowed forms, removed from a line before BAD is applied
OK_TMP='(/var)?/tmp/[<$][^[:space:]]*|(/var)?/tmp/[^[:space:]]*XXX[^[:space:]]*'

scan() { # stdin: "file:line:text" lines; stdout: those that break the rule
    local f n text rest allowed
    while IFS= read -r l; do
        f=${l%%:*}; rest=${l#*:}; n=${rest%%:*}; text=${rest#*:}
        text=$(printf '%s' "$text" | sed -E "s#$OK_TMP##g")
        while IFS=$'\t' read -r af are; do
            [ -n "$af" ] && [ "$af" = "$f" ] && text=$(printf '%s' "$text" | sed -E "s#$are##g")
        done <<<"$ALLOW"
        if printf '%s\n' "$text" | grep -qE "$BAD"; then printf '%s:%s: %s\n' "$f" "$n" "${rest#*:}"; fi
    done
}

# ---- self-test of the rule ----
# Written with % for the root slash, so that this file itself names no such path.
must_fail=(
    'a.md:1:see %work/main/README.md'
    'a.md:2:python3 -m venv %tmp/venv-capy'
    'a.md:3:`%root/.pyenv/versions/3.11.7/lib/libpython3.11.so`'
    'a.md:4:cd %home/alice/sahc'
    'a.rs:5:let p = "%tmp/hardening-sweep";'
    'a.md:6:--out %tmp/r --only fig13_'
    'a.md:7:file://%work/shared/seed/x.txt'
    'a.md:8:export CARGO_TARGET_DIR=%root'
    'a.md:9:(FMPy 0.3.32, `%tmp/venv-fmi2`)'
    'a.md:10:/var%tmp/build/x'
    'a.rs:11:format!("%tmp/{}", name)'
    'docs/HARDENING.md:12:case output = "%tmp/y.csv"'
)
must_fail=("${must_fail[@]//%//}")
must_pass=(
    'a.sh:1:logf="$(mktemp "${TMPDIR:-/tmp}/sahc-fuzz-$t.XXXXXX")"'
    'a.sh:2:dir="$(mktemp -d)"'
    'a.rs:3:let d = std::env::temp_dir().join("x");'
    'a.md:4:export CARGO_TARGET_DIR=$HOME/.cache/sahc-target'
    'a.md:5:`~/.cache/sahc-fuzz-target/x86_64-unknown-linux-gnu/release/<target> <file>`'
    'a.md:6:write into /tmp/<dir> first'
    'a.sh:7:out=/tmp/$name.csv'
    'a.sh:8:mktemp -d /tmp/sahc.XXXXXX'
    'a.md:9:files go to the temporary folder (/tmp on Linux)'
    'a.md:10:the network/work/queue and src/root/x, homework/ and roots'
    'a.md:11:/home/<user>/ is a placeholder'
    'fmi2_export/src/uri.rs:12:            "file:///tmp/a%20b/res",'
    'docs/HARDENING.md:13:case `output = "/tmp/x.csv"` / `"../../x.csv"`'
)
st=0
for l in "${must_fail[@]}"; do
    [ -n "$(printf '%s\n' "$l" | scan)" ] || { echo "self-test FAIL: not reported: $l"; st=1; }
done
for l in "${must_pass[@]}"; do
    [ -z "$(printf '%s\n' "$l" | scan)" ] || { echo "self-test FAIL: reported: $l"; st=1; }
done
[ "$st" -eq 0 ] || exit 1

# ---- the tracked files ----
found=$(git ls-files -z | tr '\0' '\n' | grep -vE "$EXCLUDE" | tr '\n' '\0' |
    xargs -0 grep -I -n -H -E '/(work|root|home|Users|tmp)(/|[^A-Za-z0-9_.-]|$)' 2>/dev/null | scan)
if [ -n "$found" ]; then
    printf '%s\n' "$found"
    echo "FAIL: $(printf '%s\n' "$found" | wc -l) line(s) name an absolute path of a build machine" \
        "(work tree, temporary folder or home directory); write a relative path, a placeholder" \
        "(<dir>) or a variable (\$TMPDIR, \$HOME) instead (rule: tests/shell/no_machine_paths.sh)"
    exit 1
fi
echo "ok   no absolute build-machine paths in $(git ls-files | grep -vcE "$EXCLUDE") tracked files"
