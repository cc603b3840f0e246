#!/usr/bin/env python3
"""Normalize a planner's temporal plan output to PDDL2.1 lines `t: (action args) [d]`, sorted by start time.
usage: normalize_plan.py IN OUT   (handles LPG-td's `t:   (A B) [D])` and `[D:x; C:y]` variants)"""
import re, sys
pat = re.compile(r'^\s*([0-9]*\.?[0-9]+(?:[eE][-+]?\d+)?)\s*:\s*\(\s*([^()]+?)\s*\)\s*\[\s*(?:D:)?\s*([0-9]*\.?[0-9]+)[^\]]*\]')
rows = []
for line in open(sys.argv[1]):
    line = line.split(';')[0] if not re.search(r'\[D:', line) else line
    m = pat.match(line)
    if m:
        rows.append((float(m.group(1)), m.group(1), m.group(2).lower(), m.group(3)))
rows.sort(key=lambda r: r[0])
with open(sys.argv[2], 'w') as f:
    for _, t, a, d in rows:
        f.write(f'{t}: ({a}) [{d}]\n')
print(len(rows))
