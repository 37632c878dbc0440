#!/usr/bin/env bash
# docs/cylinders/family.md is exactly what `aquasim family` prints for
# docs/cylinders (issue 18: the family's table is generated, not typed).
# Usage: test_family_table.sh AQUASIM REPO_ROOT
set -u
aquasim=$1
root=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$root" || exit 1
"$aquasim" family --dir docs/cylinders --out "$tmp/family.md" || { echo "aquasim family failed"; exit 1; }
if ! cmp -s "$tmp/family.md" docs/cylinders/family.md; then
  echo "docs/cylinders/family.md differs from aquasim family's output:"
  diff docs/cylinders/family.md "$tmp/family.md" | head -20
  exit 1
fi
# A bad --dir is a one-line usage error, exit 2, no output file.
"$aquasim" family --dir "$tmp/none" --out "$tmp/x.md" 2> "$tmp/err"
rc=$?
[ "$rc" -eq 2 ] || { echo "bad --dir: exit $rc, expected 2"; exit 1; }
[ ! -e "$tmp/x.md" ] || { echo "bad --dir wrote an output file"; exit 1; }
[ "$(wc -l < "$tmp/err")" -eq 1 ] || { echo "bad --dir: not one line:"; cat "$tmp/err"; exit 1; }
echo "test_family_table: ok"
