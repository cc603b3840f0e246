#!/usr/bin/env python3
"""Run a unified-planning engine on a PDDL domain/problem and write a PDDL2.1 temporal plan.
usage: run_up.py ENGINE DOMAIN PROBLEM OUTPLAN [TIMEOUT_SECONDS]
ENGINE: tamer | tamer:HEURISTIC (hff, hmax, hlandmarks, ...) | aries | aries-anytime | nextflap
Anytime engines write each improved plan to OUTPLAN.N (N=1,2,...) and the latest to OUTPLAN.
"""
import sys, time, os
from fractions import Fraction
import unified_planning as up
from unified_planning.io import PDDLReader
from unified_planning.shortcuts import OneshotPlanner, AnytimePlanner, get_environment
from unified_planning.engines import PlanGenerationResultStatus

engine, dom, prob, out = sys.argv[1:5]
timeout = float(sys.argv[5]) if len(sys.argv) > 5 else None
env = get_environment()
env.credits_stream = None
env.error_used_name = False
try:
    env.factory.add_engine('nextflap', 'up_nextflap', 'NextFLAPImpl')
except Exception as e:
    pass
t0 = time.time()
p = PDDLReader(env).parse_problem(dom, prob)
metrics = list(p.quality_metrics)
p.clear_quality_metrics()  # TAMER/LPG/NextFLAP do not declare MAKESPAN support; the plan is still scored by VAL
if engine.startswith('aries'):
    for m in metrics:
        p.add_quality_metric(m)
print(f'parsed in {time.time()-t0:.2f}s', flush=True)

def fmt(x):
    x = Fraction(x)
    if x.denominator == 1:
        return str(x.numerator)
    return f'{float(x):.6f}'

def write_plan(plan, path):
    lines = []
    for start, ai, dur in plan.timed_actions:
        args = ' '.join(str(a) for a in ai.actual_parameters)
        name = ai.action.name
        lines.append((Fraction(start), f'{fmt(start)}: ({name}{" " + args if args else ""}) [{fmt(dur) if dur is not None else 0}]'))
    lines.sort(key=lambda x: x[0])
    with open(path + '.tmp', 'w') as f:
        for _, l in lines:
            f.write(l + '\n')
    os.replace(path + '.tmp', path)

if engine == 'aries-anytime':
    with AnytimePlanner(name='aries') as planner:
        n = 0
        for res in planner.get_solutions(p, timeout=timeout):
            if res.plan is not None:
                n += 1
                write_plan(res.plan, f'{out}.{n}')
                write_plan(res.plan, out)
                print(f'plan {n} at {time.time()-t0:.2f}s status={res.status.name}', flush=True)
            else:
                print(f'status={res.status.name} at {time.time()-t0:.2f}s', flush=True)
    sys.exit(0)

params = {}
if ':' in engine:  # e.g. tamer:hff  -> TAMER with heuristic hff (default is hadd)
    engine, h = engine.split(':', 1)
    params = {'heuristic': h}
with OneshotPlanner(name=engine, params=params) as planner:
    res = planner.solve(p, timeout=timeout) if timeout else planner.solve(p)
print(f'status={res.status.name} at {time.time()-t0:.2f}s', flush=True)
for lm in (res.log_messages or [])[:20]:
    print('log:', str(lm.message)[:500])
if res.plan is not None:
    write_plan(res.plan, out)
    print('plan written', flush=True)
