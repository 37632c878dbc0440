"""Reads the QEMU exec log of tests/target/supervisor_census.cc and prints
the census of the whole supervised tick (see supervisor_census.sh). Arguments: the
image, its exec log, its console output, LIMIT (0: report only). With
CENSUS_CSV=FILE in the environment every tick is also written to FILE
(run tick, scenario, its tick, class, instructions)."""
import os
import subprocess
import sys

elf, log, console, limit = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
CLASSES = ['quiet', 'moving', 'setpoint', 'transition', 'fault', 'other']
LABEL = {'quiet': 'quiet', 'moving': 'moving', 'setpoint': 'setpoint change',
         'transition': 'state transition', 'fault': 'fault taken', 'other': 'other'}
MARKERS = ['mark_begin', 'mark_end', 'scen_begin', 'kind_baseline'] + ['kind_' + c for c in CLASSES]


def fail(msg):
    print('supervisor_census: ' + msg)
    sys.exit(1)


nm = subprocess.run(['arm-none-eabi-nm', elf], capture_output=True, text=True, check=True).stdout
addr = {}
for line in nm.splitlines():
    f = line.split()
    if len(f) == 3 and f[2] in MARKERS:
        addr[int(f[0], 16) & ~1] = f[2]
if len(addr) != len(MARKERS):
    fail('marker symbols missing from the image: ' + ', '.join(sorted(set(MARKERS) - set(addr.values()))))

if not os.path.exists(log):
    fail('no exec log: QEMU did not run the image (console: %r)' % open(console, errors='replace').read()[-300:])
# Each executed instruction is one "Trace" line whose second bracketed field
# is its PC; only the markers' entries matter, the rest are counted.
ticks = []      # (scenario index, tick in scenario, class, instructions)
baselines = []
scen, tick_in_scen, n, begun, span = -1, 0, 0, None, None
with open(log, 'rb') as f:
    for line in f:
        if not line.startswith(b'Trace'):
            continue
        n += 1
        b = line.find(b'/')
        name = addr.get(int(line[b + 1:line.find(b'/', b + 1)], 16))
        if name is None:
            continue
        if name == 'mark_begin':
            begun = n
        elif name == 'mark_end':
            if begun is None:
                fail('mark_end without mark_begin at instruction %d' % n)
            span, begun = n - begun, None
        elif name == 'scen_begin':
            scen, tick_in_scen = scen + 1, 0
        else:
            if span is None:
                fail('%s without a measured call at instruction %d' % (name, n))
            if name == 'kind_baseline':
                baselines.append(span)
            else:
                ticks.append((scen, tick_in_scen, name[5:], span))
                tick_in_scen += 1
            span = None

lines = open(console, errors='replace').read().splitlines()
seed = [l.split()[1] + ', sensor noise ' + l.split()[3] + ' um' for l in lines if l.startswith('seed ')]
scenarios = [l.split() for l in lines if l.startswith('scenario ')]
if not seed or 'end' not in lines:
    fail('the image did not run to its end (console: %r)' % lines[-3:])
if len(scenarios) != scen + 1 or len(baselines) != scen + 1:
    fail('%d scenario reports, %d scenario markers, %d baselines' % (len(scenarios), scen + 1, len(baselines)))
if len(set(baselines)) != 1:
    fail('the empty call does not take the same count every time: %s' % sorted(set(baselines)))
base = baselines[0]
names = [s[1] for s in scenarios]
if sum(int(s[3]) for s in scenarios) != len(ticks):
    fail('%d ticks reported, %d counted' % (sum(int(s[3]) for s in scenarios), len(ticks)))

print('Whole supervised tick census on the Cortex-M4F (QEMU mps2-an386, qemu-m4f flags), seed %s,'
      ' %d ticks in %d scenarios;' % (seed[0], len(ticks), len(names)))
print('instructions per tick, the empty call (%d) subtracted:' % base)
print('| class | ticks | median | p99 | max |')
print('|---|---:|---:|---:|---:|')
worst = None
for c in CLASSES:
    v = sorted(t[3] - base for t in ticks if t[2] == c)
    if not v:
        print('| %s | 0 | - | - | - |' % LABEL[c])
        continue
    p99 = v[min(len(v) - 1, (99 * len(v) + 99) // 100 - 1)]  # nearest rank
    print('| %s | %d | %d | %d | %d |' % (LABEL[c], len(v), v[(len(v) - 1) // 2], p99, v[-1]))
allv = sorted(t[3] - base for t in ticks)
print('| all | %d | %d | %d | %d |' % (len(allv), allv[(len(allv) - 1) // 2],
                                      allv[min(len(allv) - 1, (99 * len(allv) + 99) // 100 - 1)], allv[-1]))
for i, t in enumerate(ticks):
    if worst is None or t[3] > ticks[worst][3]:
        worst = i
w = ticks[worst]
print('worst tick: %d instructions, tick %d of the run (scenario %s, its tick %d), class %s'
      % (w[3] - base, worst, names[w[0]], w[1], LABEL[w[2]]))
print('five worst: ' + '; '.join('%d (%s tick %d, %s)' % (t[3] - base, names[t[0]], t[1], LABEL[t[2]])
                                 for t in sorted(ticks, key=lambda t: -t[3])[:5]))
print('per scenario, max (median):', ', '.join(
    '%s %d (%d)' % (nm_, max(t[3] for t in ticks if t[0] == i) - base,
                    sorted(t[3] for t in ticks if t[0] == i)[(sum(1 for t in ticks if t[0] == i) - 1) // 2] - base)
    for i, nm_ in enumerate(names)))
if limit:
    over = [t for t in ticks if t[3] - base > limit]
    print('%d ticks take more than %d instructions%s' % (len(over), limit, ''.join(
        ', %d %s' % (sum(1 for t in over if t[2] == c), LABEL[c]) for c in CLASSES if any(t[2] == c for t in over))))
if os.environ.get('CENSUS_CSV'):
    with open(os.environ['CENSUS_CSV'], 'w') as out:
        out.write('run_tick,scenario,tick,class,instructions\n')
        for i, t in enumerate(ticks):
            out.write('%d,%s,%d,%s,%d\n' % (i, names[t[0]], t[1], t[2], t[3] - base))
bad = [s for s in scenarios if s[-1] != 'ok']
for s in bad:
    print('FAIL: scenario %s did not do what it was built to show: %s' % (s[1], ' '.join(s[2:-1])))
if bad:
    sys.exit(1)
if limit and w[3] - base > limit:
    print('FAIL: tick %d takes %d > %d instructions' % (worst, w[3] - base, limit))
    sys.exit(1)
