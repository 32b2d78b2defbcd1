#!/usr/bin/env python3
# rebuild_count.py BUILD HEADER... — for a configured build directory, how many
# compiled objects include each header (g++ -M over every compile command):
# the objects that touching the header rebuilds. Run from the repository root.
import json, subprocess, sys, shlex, os
build, headers = sys.argv[1], sys.argv[2:]
cmds = json.loads(subprocess.check_output(['ninja', '-C', build, '-t', 'compdb'], text=True))
cmds = [c for c in cmds if c['file'].endswith('.cpp') and '-o' in c['command']]
counts = {h: 0 for h in headers}
total = 0
for c in cmds:
    args = shlex.split(c['command'])
    i = args.index('-o'); args = args[:i] + args[i+2:]
    b=[];skip=False
    for x in args:
        if skip: skip=False; continue
        if x in ('-MF','-MT','-MQ'): skip=True; continue
        if x.startswith('-MD'): continue
        b.append(x)
    args=b
    out = subprocess.run(args + ['-M', '-MG'], cwd=c['directory'], capture_output=True, text=True).stdout
    total += 1
    for h in headers:
        if h in out: counts[h] += 1
print('objects', total)
for h in headers: print(h, counts[h])
