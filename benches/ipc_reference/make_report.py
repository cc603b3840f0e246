#!/usr/bin/env python3
"""Collect runs/*/*/result.json into results.json and results.md."""
import json, os, glob, subprocess
HERE = os.path.dirname(os.path.abspath(__file__))
PLANNERS = ['tamer', 'lpg', 'nextflap', 'aries']
LABEL = {'tamer': 'TAMER (up-tamer)', 'lpg': 'LPG-td 1.4 (up-lpg binary, anytime)',
         'nextflap': 'NextFLAP (up-nextflap)', 'aries': 'Aries (up-aries, anytime)'}
def dom(i): return 'upp' if i <= 10 else ('etipp-4engine' if i <= 20 else 'etipp-2engine')
R = {}
for f in glob.glob(f'{HERE}/runs/*/*/result.json'):
    r = json.load(open(f)); R[(r['planner'], r['instance'])] = r
planners = [p for p in PLANNERS if any(k[0] == p for k in R)]
out = {p: {str(i): (R[(p, i)]['makespan'] if (p, i) in R else None) for i in range(1, 31)} for p in planners}
json.dump(out, open(f'{HERE}/results.json', 'w'), indent=1)

def fmtnum(x):
    return f'{x:.3f}'.rstrip('0').rstrip('.')
def cell(p, i):
    r = R.get((p, i))
    if r is None: return 'not run'
    if r['status'] == 'solved':
        s = fmtnum(r['makespan'])
        if r['n_plans'] > 1: s += f" ({r['n_plans']} plans)"
        return s
    if r['status'] == 'invalid':
        extra = ''
        if r.get('best_valid_only_at_t0.0001') is not None:
            extra = f"; valid at -t 0.0001: {fmtnum(r['best_valid_only_at_t0.0001'])}"
        return f"— invalid ({r['n_plans']} plan{'s' if r['n_plans'] != 1 else ''} rejected by VAL{extra})"
    if r['status'] == 'timeout': return '— timeout'
    txt = open(f"{HERE}/runs/{p}/{i}/stdout.txt").read()
    why = 'Problem size too large (LPG compiled MAX_VARS exceeded)' if 'Problem size too large' in txt else \
        ([l for l in txt.splitlines() if l.strip()] or ['?'])[-1][:80]
    return f"— {r['status']} (rc={r['returncode']}: {why})"

L = ['# Reference temporal planners on IPC-2008 PARC printer (temporal satisficing)', '',
     'Makespan = VAL "Final value" (`Validate -t 0.001 domain problem plan`) of the best VAL-valid plan the planner',
     'wrote within 60 s wall clock (anytime planners: best of all plans written). "—" = no VAL-valid plan; reason given.', '',
     '| # | domain | file | ' + ' | '.join(LABEL[p] for p in planners) + ' |',
     '|---|---|---|' + '---|' * len(planners)]
for i in range(1, 31):
    L.append(f'| {i} | {dom(i)} | instance-{i}.pddl | ' + ' | '.join(cell(p, i) for p in planners) + ' |')
L += ['', '## Summary', '', '| planner | VAL-valid (of 30) | plans rejected by VAL | timeout (no plan) | other |', '|---|---|---|---|---|']
for p in planners:
    st = [R[(p, i)]['status'] for i in range(1, 31) if (p, i) in R]
    L.append(f"| {LABEL[p]} | {st.count('solved')} | {st.count('invalid')} | {st.count('timeout')} | {len(st) - st.count('solved') - st.count('invalid') - st.count('timeout')} |")
L += ['', '## Run times (s, wall clock, incl. Python/UP start-up; 60 = hit the limit)', '',
      '| # | ' + ' | '.join(planners) + ' |', '|---|' + '---|' * len(planners)]
for i in range(1, 31):
    L.append(f'| {i} | ' + ' | '.join(str(R[(p, i)]['elapsed_s']) if (p, i) in R else '' for p in planners) + ' |')

# ---- informative only: what the planner itself claims for plans VAL rejected ----
import re
def claimed(p, i):
    r = R.get((p, i))
    if not r or r['status'] != 'invalid': return None
    vals = []
    for pl in r['plans']:
        f = os.path.join(HERE, pl['file'])
        if p == 'lpg':
            n = f.rsplit('.', 1)[1]
            sol = f'{HERE}/runs/lpg/{i}/plan.lpg_{n}.SOL'
            m = re.search(r'; MakeSpan\s+([0-9.]+)', open(sol).read())
            if m: vals.append(float(m.group(1)))
        else:
            ends = [float(m.group(1)) + float(m.group(2)) for m in
                    re.finditer(r'^([0-9.]+):\s*\(.*?\)\s*\[([0-9.]+)\]', open(f).read(), re.M)]
            if ends: vals.append(max(ends))
    return min(vals) if vals else None
diag = {}
for p in planners:
    f = f'{HERE}/diagnosis_{p}.json'
    if os.path.exists(f): diag[p] = {int(k): v for k, v in json.load(open(f)).items()}
inval = [p for p in planners if any(R.get((p, i), {}).get('status') == 'invalid' for i in range(1, 31))]
unv = {p: {str(i): claimed(p, i) for i in range(1, 31)} for p in inval}
json.dump(unv, open(f'{HERE}/results_unvalidated.json', 'w'), indent=1)
if inval:
    L += ['', '## For information only: makespans of plans that VAL REJECTED', '',
          'NOT reference values: these plans fail VAL. LPG-td value = the `; MakeSpan` it writes in its best .SOL file;',
          'NextFLAP value = max(start + duration) of the plan as returned through up-nextflap. First VAL failure (first plan) shown.', '',
          '| # | domain | ' + ' | '.join(f'{LABEL[p]}: claimed makespan | first VAL failure' for p in inval) + ' |',
          '|---|---|' + '---|---|' * len(inval)]
    for i in range(1, 31):
        row = []
        for p in inval:
            c = unv[p][str(i)]
            d = diag.get(p, {}).get(i)
            row += [fmtnum(c) if c is not None else '', (d[0] if d else '')]
        if any(row):
            L.append(f'| {i} | {dom(i)} | ' + ' | '.join(row) + ' |')
if os.path.exists(f'{HERE}/notes.md'):
    L += ['', open(f'{HERE}/notes.md').read()]
open(f'{HERE}/results.md', 'w').write('\n'.join(L) + '\n')
print('\n'.join(L))
