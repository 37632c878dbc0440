#!/usr/bin/env bash
# Docs as tests (issue 19): every command line in the code blocks of
# README.md and docs/*.md runs, in document order, and must exit 0; where
# a block quotes a command's output (lines after it that are not commands
# or comments), each quoted line must be a line of what it printed ("…"
# stands for any text). doc_commands.awk says what a command line is.
#
#   test_docs.sh [--with-images] SOURCE_DIR HOST_BUILD_DIR [DOC...]   (default: README.md docs/*.md)
#
# Without --with-images (ctest test_docs, label docs, about 45 s here) the
# lines that need the QEMU or STM32 image are not run; with it (ctest
# test_docs_images, label target) they run too, where that build exists:
# a PIL run on QEMU costs 10-20 s on this loaded 2-core machine, so they
# are the target label's, like the other QEMU tests.
#
# Where they run: a scratch directory with a copy of README.md and docs/
# (commands that regenerate a committed figure write the copy) and
# build/<preset> linked to the real builds, so `build/host/bin/aquasim`
# and bare `aquasim` both work. Board lines (`--serial /dev/ttyUSB0`) run
# against a virtual axis in real time (`aquasim virtual-axis --speed 1`,
# the defaults applied, as after step 4 of the bench procedure); after a
# line that switches it to link mode (`run`/`identify-run --serial`) a
# fresh one is started. A doc that starts its own virtual axis (a line
# ending in `&`, docs/commissioning.md) gets it in the background, and
# the test waits (bounded poll) for its --link path.
# Not run, each reported: synopsis lines (` [--`); lines needing the QEMU
# or STM32 image when that build does not exist; build commands (cmake,
# bash tests/run_all.sh: this test runs inside that build). Shortened, each
# reported: `aquabench montecarlo --plants 10000` (2 min) runs 100 plants,
# `aquabench jitter` 1 s instead of 10 s, `identify-run --pil` 0.5 s,
# `aquabench family-mc --draws 1000` (about 35 min) 2 draws per cylinder.
set -u
images=0
[ "${1:-}" = --with-images ] && { images=1; shift; }
src="$1"; build="$2"; shift 2
[ $# -gt 0 ] || set -- README.md $(cd "$src" && ls docs/*.md)
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; rm -rf "$work"' EXIT
cp "$src/README.md" "$work/"
cp -r "$src/docs" "$work/docs"
mkdir -p "$work/build"
ln -s "$build" "$work/build/host"
for p in qemu-m4f qemu-m0 cortex-m4f cortex-m4f-ssi; do
  [ -d "$(dirname "$build")/$p" ] && ln -s "$(dirname "$build")/$p" "$work/build/$p"
done
fails=0; ran=0; skipped=0

# The preamble of every generated script: the shared virtual axis.
cat >"$work/preamble.sh" <<'PRE'
cd "$WORK"
export PATH="$WORK/build/host/bin:$PATH"
fails=0
fail() { echo "FAILED: $*" >&2; fails=$((fails + 1)); }
until_exists() { for _ in $(seq 500); do [ -e "$1" ] && return 0; sleep 0.02; done; return 1; }
axis_pid=""
axis() {  # (re)starts the shared virtual axis with the defaults applied
  if [ -n "$axis_pid" ]; then kill -TERM "$axis_pid"; wait "$axis_pid"; fi
  aquasim virtual-axis --speed 1 --link "$WORK/ttyUSB0" >"$WORK/axis.log" 2>&1 & axis_pid=$!
  until_exists "$WORK/ttyUSB0" || fail "the shared virtual axis did not start"
  aquasim params --out "$WORK/defaults.params" && aquasim board params-apply --params "$WORK/defaults.params" \
    --serial "$WORK/ttyUSB0" >/dev/null || fail "the shared virtual axis refused the defaults"
}
# check_quoted OUT FILE: each line of FILE (quoted output) is a line of OUT.
check_quoted() {
  while IFS= read -r q; do
    local pat; pat=$(printf '%s' "$q" | sed 's/[][\.*^$/]/\\&/g; s/…/.*/g')
    sed 's/^[ \t]*//' "$1" | grep -qx -- "$pat" || { echo "    quoted line not printed: $q" >&2; return 1; }
  done <"$2"
}
PRE

for doc in "$@"; do
  script="$work/run_$(echo "$doc" | tr '/.' '__').sh"
  { echo "WORK='$work'"; cat "$work/preamble.sh"; } >"$script"
  n=0; uses_axis=0
  (cd "$src" && awk -f tests/docs/doc_commands.awk "$doc") >"$work/records"
  grep -q $'^CMD\t.*/dev/ttyUSB0' "$work/records" && uses_axis=1
  [ $uses_axis -eq 1 ] && echo "axis" >>"$script"
  while IFS=$'\t' read -r kind where cmd; do
    if [ "$kind" = OUT ]; then
      printf '%s\n' "$cmd" >>"$work/quoted.$n"
      continue
    fi
    n=$((n + 1))
    if [[ "$cmd" == *" [--"* ]]; then echo "skip $where (a synopsis): $cmd"; skipped=$((skipped + 1)); continue; fi
    imgs=$(grep -oE 'build/(qemu-m4f|qemu-m0|cortex-m4f|cortex-m4f-ssi)/bin/[A-Za-z0-9_]+\.elf' <<<"$cmd")
    if [ -n "$imgs" ] && [ $images -eq 0 ]; then
      echo "skip $where (needs an image: test_docs_images runs it): $cmd"; skipped=$((skipped + 1)); continue
    fi
    missing=""
    for img in $imgs; do [ -e "$work/$img" ] || missing="$missing $img"; done
    if [ -n "$missing" ]; then
      echo "skip $where (needs$missing, not built): $cmd"; skipped=$((skipped + 1)); continue
    fi
    run="$cmd"
    run=${run//--plants 10000/--plants 100}
    run=${run//family-mc --draws 1000/family-mc --draws 2}
    # The identification experiment on the QEMU image: 0.5 s of it (20 s,
    # its default, is 5 minutes of QEMU here).
    if [[ "$run" == *"identify-run --pil"* ]]; then
      run=$(sed -E 's/--duration [0-9.]+//' <<<"$run"); run="$run --duration 0.5"
    fi
    if [[ "$run" == *"aquabench jitter"* ]]; then
      run=$(sed -E 's/--seconds [0-9]+//' <<<"$run"); run="$run --seconds 1"
    fi
    run=${run//\/dev\/ttyUSB0/$work/ttyUSB0}
    [ "$run" != "$cmd" ] && echo "as   $where: $run" || echo "run  $where: $cmd"
    ran=$((ran + 1))
    q="$work/quoted.$n"
    {
      if [[ "$run" == *" &" ]]; then
        printf '%s\n' "$run"
        link=$(grep -oE -- '--link [^ ]+' <<<"$run" | cut -d' ' -f2)
        [ -n "$link" ] && printf 'until_exists %q || fail %q\n' "$link" "$where: no $link"
      else
        printf '{ %s\n} >"$WORK/out.%d" 2>&1; rc=$?\n' "$run" "$n"
        printf 'if [ $rc -ne 0 ]; then fail "exit $rc:" %q; sed "s/^/    /" "$WORK/out.%d" | tail -5 >&2; fi\n' \
          "$where: $cmd" "$n"
        printf '[ -e %q ] && { check_quoted "$WORK/out.%d" %q || fail %q; }\n' "$q" "$n" "$q" "$where: output differs"
        if [[ "$run" == *"$work/ttyUSB0"* && "$run" =~ (^|/)aquasim\ (run|identify-run)\  ]]; then
          echo "axis  # link mode is for good: a fresh board"
        fi
      fi
    } >>"$script"
  done <"$work/records"
  echo 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; exit $fails' >>"$script"
  # Raised priority (where allowed): a master process held off the CPU for
  # 50 ms while the axis is ACTIVE would trip the board's link monitor, as
  # it would at a rig; nice only narrows that window on a loaded machine.
  nice -n -10 bash "$script" 2>&1 | grep -v '^nice: cannot set niceness'; f=${PIPESTATUS[0]}
  fails=$((fails + f))
  rm -f "$work"/quoted.*
done
echo "test_docs: $ran lines run, $skipped not run, $fails failed"
[ "$fails" -eq 0 ]
