"""The count the marker scripts (trace_cost.sh) take
from QEMU's exec log of a bare-metal image: for each of the first N calls
of mark_begin(), the instructions executed strictly between entering it
and entering the next mark_end(), less mark_begin's own body (bx lr) and
the call of mark_end. Usage as a module: spans(elf, log, n, who); an
image without the markers, a run that left no log or too few marker pairs
ends the script with one line naming `who` and exit 1."""
import re
import subprocess
import sys


def spans(elf, log, n, who):
    nm = subprocess.run(['arm-none-eabi-nm', elf], capture_output=True, text=True).stdout
    addr = lambda name: int([l for l in nm.splitlines() if l.endswith(' ' + name)][0].split()[0], 16)
    try:
        begin, end = addr('mark_begin'), addr('mark_end')
    except IndexError:
        print(f'{who}: mark_begin or mark_end missing from {elf}')
        sys.exit(1)
    try:
        with open(log) as f:
            pcs = [int(m.group(1), 16) for m in (re.search(r'Trace [^\[]*\[[0-9a-f]+/([0-9a-f]+)/', l) for l in f) if m]
    except OSError:
        print(f'{who}: no exec log: QEMU did not run the image')
        sys.exit(1)
    counts, i = [], 0
    try:
        while len(counts) < n:
            b = pcs.index(begin, i)
            e = pcs.index(end, b)
            counts.append(e - b - 2)
            i = e
    except ValueError:
        print(f'{who}: {len(counts)} of {n} measured calls in the exec log (the run was cut short)')
        sys.exit(1)
    return counts
