#!/usr/bin/env bash
# Mutation testing of chosen firmware files against chosen tests: one
# operator or constant changed at a time (tests/mutation/mutate.cc finds the
# sites and draws a seeded sample), the affected tests rebuilt and run, and
# every mutant reported killed (a test failed), survived (every test passed)
# or did-not-compile. Needs a configured build directory (its
# compile_commands.json gives the exact compile command of each test).
#
# usage: run_mutants.sh --build DIR --mutate BIN --seed S --count N
#                       [--expect-killed] [--report FILE] [--skip FILE]
#                       --files "F..." --tests "T..."
#   F: firmware headers to mutate, relative to the source root
#   T: test sources (header-only tests: firmware headers and tests/check.h)
#      relative to the source root, each compiled and linked on its own
#
# Nothing in the source tree changes: the mutant is written into a scratch
# copy of firmware/, hal/include and tests/ (mktemp), and each test is
# compiled from there with its own command, at -O1 instead of -O3 (the
# same code paths, a third of the compile time). --expect-killed: exit 1
# unless every compiled mutant was killed. --skip FILE: mutants already
# judged (tests/mutation/equivalent.txt: file, from, to and the trimmed
# source line, tab-separated, then the verdict and why: equivalent, or an
# open survivor with its owner), reported with that verdict and not built;
# they count among the COUNT drawn. Bad usage: one line, exit 2.
set -u
build= mutate= seed=1 count=30 files= tests= expect=0 report= skip=
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --mutate) mutate=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --count) count=$2; shift 2 ;;
    --files) files=$2; shift 2 ;;
    --tests) tests=$2; shift 2 ;;
    --report) report=$2; shift 2 ;;
    --skip) skip=$2; shift 2 ;;
    --expect-killed) expect=1; shift ;;
    *) echo "run_mutants.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
root=$(cd "$(dirname "$0")/../.." && pwd)
[ -n "$build" ] && [ -f "$build/compile_commands.json" ] || { echo "run_mutants.sh: --build DIR with compile_commands.json needed" >&2; exit 2; }
[ -n "$mutate" ] && [ -x "$mutate" ] || { echo "run_mutants.sh: --mutate BIN (the mutate tool) needed" >&2; exit 2; }
[ -n "$files" ] && [ -n "$tests" ] || { echo "run_mutants.sh: --files and --tests needed" >&2; exit 2; }
case "$seed$count" in *[!0-9]*|'') echo "run_mutants.sh: --seed and --count take integers" >&2; exit 2 ;; esac
[ -z "$skip" ] || [ -f "$skip" ] || { echo "run_mutants.sh: no skip file $skip" >&2; exit 2; }

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
mkdir -p "$scratch/src/hal" "$scratch/obj"
cp -r "$root/firmware" "$scratch/src/firmware"
cp -r "$root/hal/include" "$scratch/src/hal/include"
cp -r "$root/tests" "$scratch/src/tests"

# Each test's compile command from compile_commands.json, pointed at the
# scratch copy (sources and include directories), -O1, object in obj/.
declare -A compile
for t in $tests; do
  line=$(grep -F "\"command\":" "$build/compile_commands.json" | grep -F -- "-c $root/$t\"" | head -1)
  [ -n "$line" ] || { echo "run_mutants.sh: no compile command for $t in $build" >&2; exit 2; }
  cmd=${line#*\"command\": \"}
  cmd=${cmd%\",}
  cmd=${cmd%\"}
  cmd=${cmd//$root\//$scratch/src/}
  cmd=${cmd//-O3/-O1}
  cmd=$(printf '%s' "$cmd" | sed -E "s# -o [^ ]+ # -o $scratch/obj/$(basename "$t").o #")
  compile[$t]=$cmd
done

# The tests must pass on the unmutated copy first.
build_and_run() {  # $1: label; prints killed / survived / did-not-compile
  local t name ok=1
  for t in $tests; do
    name=$(basename "$t" .cc)
    (cd "$scratch/obj" && eval "${compile[$t]}" 2>/dev/null && c++ -O1 "$name.cc.o" -o "$name") || { echo did-not-compile; return; }
  done
  for t in $tests; do
    name=$(basename "$t" .cc)
    if ! timeout 120 "$scratch/obj/$name" > /dev/null 2>&1; then ok=0; break; fi
  done
  [ $ok = 1 ] && echo survived || echo killed
}
base=$(build_and_run baseline)
[ "$base" = survived ] || { echo "run_mutants.sh: the tests do not pass unmutated ($base)" >&2; exit 2; }

rel_files=
for f in $files; do rel_files="$rel_files $f"; done
# The first COUNT sites in draw order.
mapfile -t picks < <(cd "$root" && "$mutate" pick "$seed" "$count" $rel_files)
killed=0 survived=0 broken=0 equivalent=0 ran=0
out=$(mktemp)
for p in "${picks[@]}"; do
  file=${p%% *}; rest=${p#* }; index=${rest%% *}; what=${rest#* }
  if [ -n "$skip" ]; then
    n=${what#line }; n=${n%%:*}
    from=${what#*: \'}; from=${from%%\' -> *}
    to=${what##* -> \'}; to=${to%\'}
    src=$(sed -n "${n}p" "$root/$file" | sed -E 's/^[[:space:]]+//; s/[[:space:]]+$//')
    key=$(printf '%s\t%s\t%s\t%s' "$file" "$from" "$to" "$src")
    verdict=$(grep -v '^#' "$skip" | awk -F '\t' -v k="$key" '($1 "\t" $2 "\t" $3 "\t" $4) == k { print $5; exit }')
    if [ -n "$verdict" ]; then
      equivalent=$((equivalent + 1))
      printf '%-16s %s #%s %s\n' "${verdict%%:*}" "$file" "$index" "$what" | tee -a "$out"
      continue
    fi
  fi
  ran=$((ran + 1))
  cp "$root/$file" "$scratch/src/$file.orig"
  "$mutate" write "$root/$file" "$index" "$scratch/src/$file" > /dev/null || exit 2
  verdict=$(build_and_run "$file $index")
  mv "$scratch/src/$file.orig" "$scratch/src/$file"
  case $verdict in killed) killed=$((killed + 1)) ;; survived) survived=$((survived + 1)) ;; *) broken=$((broken + 1)) ;; esac
  printf '%-16s %s #%s %s\n' "$verdict" "$file" "$index" "$what" | tee -a "$out"
done
compiled=$((killed + survived))
pct=0; [ $compiled -gt 0 ] && pct=$((100 * killed / compiled))
summary="mutants: $ran (seed $seed): killed $killed, survived $survived, did-not-compile $broken; killed $pct % of those that compiled; $equivalent already judged (equivalent or open, --skip) not built"
echo "$summary"
if [ -n "$report" ]; then { cat "$out"; echo "$summary"; } > "$report"; fi
rm -f "$out"
[ $expect = 1 ] && [ $survived -gt 0 ] && exit 1
exit 0
