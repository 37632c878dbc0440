#!/usr/bin/env bash
# Both tools' help as a user meets it: `tool --help`, `tool help`,
# `tool help <cmd>` and `tool <cmd> --help` exit 0 on stdout; every flag a
# command's help names is known to its parser (given with a bad trailing
# flag, the error is about the trailing flag, never "unknown flag" for it),
# and a flag the help does not name is refused as unknown.
set -u
sim="$1"; bench="$2"
fails=0
fail() { echo "FAILED: $*" >&2; fails=$((fails + 1)); }

# check_tool EXE CMD...: the CMDs must be listed; every command the tool's
# own overview lists is then checked (so a new command cannot skip this).
check_tool() {
  local exe="$1"; shift
  local tool; tool=$(basename "$exe")
  local listed; listed=$("$exe" --help | sed -n '/^commands:/,/^$/p' | grep -oE '^  [a-z][a-z-]*' | sed 's/^  //')
  for cmd in "$@"; do echo "$listed" | grep -qx "$cmd" || fail "$tool --help does not list $cmd"; done
  set -- $listed
  "$exe" help --help >/dev/null 2>&1 || fail "$tool help --help exited $?"
  for top in --help -h help; do
    "$exe" $top >/tmp/help.$$ 2>&1 || fail "$tool $top exited $?"
    for cmd in "$@"; do grep -q "^  $cmd " /tmp/help.$$ || fail "$tool $top does not list $cmd"; done
  done
  for cmd in "$@"; do
    local help; help=$("$exe" "$cmd" --help) || fail "$tool $cmd --help exited $?"
    [ "$help" = "$("$exe" help "$cmd")" ] || fail "$tool help $cmd differs from $tool $cmd --help"
    [ "$help" = "$("$exe" "$cmd" -h)" ] || fail "$tool $cmd -h differs from --help"
    echo "$help" | grep -q "^usage: $tool $cmd" || fail "$tool $cmd --help lacks its usage line"
    local flags; flags=$(echo "$help" | grep -oE '^  --[a-z0-9-]+' | sed 's/^  //' | grep -v -- '^--help$')
    # A command may take no flags (aquabench alarms); then help says so by
    # listing --help alone.
    [ -n "$flags" ] || echo "$help" | grep -q -- '^  --help, -h' || fail "$tool $cmd --help lists no flags"
    for f in $flags; do
      local err; err=$("$exe" "$cmd" "$f" --zz-not-a-flag 2>&1 >/dev/null)
      [ $? -eq 2 ] || fail "$tool $cmd $f --zz-not-a-flag did not exit 2"
      case "$err" in *"unknown flag '$f'"*) fail "$tool $cmd: help lists $f but the parser refuses it";; esac
    done
    local err; err=$("$exe" "$cmd" --zz-not-a-flag 2>&1 >/dev/null)
    case "$err" in *"unknown flag '--zz-not-a-flag'"*) ;; *) fail "$tool $cmd accepts an unlisted flag: $err";; esac
  done
  "$exe" help no-such-command >/dev/null 2>&1; [ $? -eq 2 ] || fail "$tool help no-such-command did not exit 2"
}

check_tool "$sim" design params run paper identify-run identify faults plot board virtual-axis
check_tool "$bench" jitter step sim montecarlo target alarms
rm -f /tmp/help.$$
echo "test_help: $fails failed"
[ "$fails" -eq 0 ]
