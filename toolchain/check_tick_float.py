#!/usr/bin/env python3
"""Build-time check of an FPU-less image: no float or soft-float routine is
reachable from the tick entry.

The call graph is the linked image's own: its disassembly (the cross
objdump), one node per function symbol, one edge per direct call or branch
into another function (bl, and b/b.n/b.w/beq... to a symbol other than the
branch's own function: tail calls). A reachable function counts as float
when its name is a soft-float routine of libgcc's ARM run-time ABI
(__aeabi_f*/__aeabi_d* and the conversions __aeabi_[u]i2f/d, [u]l2f/d,
and the generic __addsf3, __muldf3, __fixsfsi, __floatsisf, __extendsfdf2,
... names) or of libm (sinf, sqrt, ...). An indirect call (blx/bx through
a register other than lr) in a reachable function cannot be followed, so
it fails the check too, unless the function is one of libgcc's Thumb-1
switch helpers (__gnu_thumb1_case_*), which only jump back into a table in
their caller.

usage: check_tick_float.py OBJDUMP IMAGE.elf ROOT [--delete-on-failure]
Prints one line (the count of reachable functions) and exits 0, or prints
each float routine reached with the call path to it and exits 1 (deleting
the image with --delete-on-failure, so that the next build fails again).
"""
import os
import re
import subprocess
import sys

FLOAT = re.compile(
    r'^(__aeabi_(f|d)[a-z0-9]+|__aeabi_(u?i|u?l)2(f|d)'
    r'|__(add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|unord)(sf|df)[23]'
    r'|__(fix|fixuns)(sf|df)(si|di)|__float(un)?(si|di)(sf|df)'
    r'|__extendsfdf2|__truncdfsf2'
    r'|(sin|cos|tan|sqrt|exp|log|pow|atan2?|fabs|floor|ceil|round|fmod|hypot)f?)$')
SWITCH_HELPER = re.compile(r'^__gnu_thumb1_case_')
FUNC = re.compile(r'^([0-9a-f]+) <([^>]+)>:$')
BRANCH = re.compile(r'^\s*[0-9a-f]+:\s+(bl|blx|b|b\.n|b\.w|b[a-z]{2}(\.n|\.w)?)\s+[0-9a-f]+ <([^>+]+)(\+0x[0-9a-f]+)?>')
INDIRECT = re.compile(r'^\s*[0-9a-f]+:\s+(blx|bx)\s+(r[0-9]+|ip|sl|fp)\b')


def graph(objdump, elf):
    out = subprocess.run([objdump, '-d', '--no-show-raw-insn', elf], check=True,
                         capture_output=True, text=True).stdout
    callees, indirect, current = {}, {}, None
    for line in out.splitlines():
        m = FUNC.match(line)
        if m:
            current = m.group(2)
            callees.setdefault(current, set())
            continue
        if current is None:
            continue
        m = BRANCH.match(line)
        if m:
            target = m.group(3)
            if target != current:
                callees[current].add(target)
            continue
        if INDIRECT.match(line):
            indirect.setdefault(current, []).append(line.strip())
    return callees, indirect


def demangler(objdump, symbols):
    """Readable names (the cross c++filt beside objdump, without the
    parameter lists); the symbols themselves where it is missing."""
    filt = objdump[:-len('objdump')] + 'c++filt' if objdump.endswith('objdump') else 'c++filt'
    try:
        out = subprocess.run([filt, '--no-params'], input='\n'.join(symbols), check=True,
                             capture_output=True, text=True).stdout.splitlines()
    except (OSError, subprocess.CalledProcessError):
        out = []
    if len(out) != len(symbols):
        out = symbols
    return dict(zip(symbols, out))


def main(argv):
    if len(argv) < 4:
        print('usage: check_tick_float.py OBJDUMP IMAGE.elf ROOT [--delete-on-failure]', file=sys.stderr)
        return 2
    objdump, elf, root = argv[1:4]
    delete = '--delete-on-failure' in argv[4:]
    callees, indirect = graph(objdump, elf)
    if root not in callees:
        print('%s: no function %s in the image' % (elf, root), file=sys.stderr)
        return 2
    parent, order = {root: None}, [root]
    for f in order:  # breadth first: each path found is a shortest one
        if SWITCH_HELPER.match(f):
            continue
        for c in sorted(callees.get(f, ())):
            if c not in parent:
                parent[c] = f
                order.append(c)
    names = demangler(objdump, order)
    problems = []
    for f in order:
        if FLOAT.match(f):
            path, p = [], f
            while p is not None:
                path.append(p)
                p = parent[p]
            problems.append('float routine %s reachable: %s' % (f, ' -> '.join(names[q] for q in reversed(path))))
        elif f in indirect and not SWITCH_HELPER.match(f):
            problems.append('indirect call in %s (%s) cannot be followed' % (f, indirect[f][0]))
    if problems:
        for p in problems:
            print('%s: %s' % (os.path.basename(elf), p), file=sys.stderr)
        print('%s: %d float or unfollowable call(s) on the tick path from %s' %
              (os.path.basename(elf), len(problems), root), file=sys.stderr)
        if delete:
            os.remove(elf)
        return 1
    print('%s: %d functions reachable from %s, no float or soft-float routine' %
          (os.path.basename(elf), len(order), root))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
