#!/usr/bin/env bash
# Issue 20: the fixed-point loop's unsupervised tick (every estimator, the
# setpoint, profiled and streamed modes) compiled for -mcpu=cortex-m0 calls
# no soft-float routine; the same tick over float (the control: the check
# can fail) calls them. Usage: test_fixed_tick_no_float.sh SOURCE_DIR
set -u
src=${1:?usage: test_fixed_tick_no_float.sh SOURCE_DIR}
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
inc=""
for d in firmware/core firmware/loop firmware/motion firmware/supervisor firmware/timing firmware/ident firmware/params firmware/technician hal; do
  inc="$inc -I$src/$d/include"
done
fails=0
fail() { echo "FAILED: $*" >&2; fails=$((fails + 1)); }
# Soft-float and soft-double helpers of the ARM EABI and of libgcc.
float_calls='bl[[:space:]]+(__aeabi_(f|d)[a-z0-9]*|__aeabi_[a-z0-9]*2(f|d)|__(add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|unord)[sd]f[23]|__(fix|float)[a-z]*[sd]f[a-z]*|__extendsfdf2|__truncdfsf2)\b'
for scalar in "aquaservo::loop::StepFixed" float; do
  s="$work/tick_${scalar//[^a-z]/_}.s"
  arm-none-eabi-g++ -std=c++20 -O2 -mcpu=cortex-m0 -mthumb -fno-exceptions -fno-rtti -ffp-contract=off \
    -DSCALAR="$scalar" $inc -S "$src/tests/target/fixed_tick_m0.cc" -o "$s" || { fail "$scalar: compile"; continue; }
  n=$(grep -cE "$float_calls" "$s")
  if [ "$scalar" = float ]; then
    [ "$n" -gt 0 ] || fail "the float tick calls no soft-float routine: the check cannot see them"
  else
    [ "$n" -eq 0 ] || fail "the fixed-point tick calls soft float: $(grep -oE "$float_calls" "$s" | sort -u | tr '\n' ' ')"
    grep -qE 'bl[[:space:]]+_ZN9aquaservo4core13fixed_mul_raw' "$s" || fail "the fixed-point tick was not compiled"
  fi
  echo "$scalar: $n soft-float calls in the tick"
done
echo "test_fixed_tick_no_float: $fails failed"
[ "$fails" -eq 0 ]
