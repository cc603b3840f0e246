#!/bin/bash
# Re-run everything: bash run_all.sh [planner ...]   (default: tamer lpg nextflap aries)
# 60 s wall clock per run, 2 runs in parallel. Results: runs/*/*/result.json, then make_report.py.
cd "$(dirname "$0")"
PLANNERS="${@:-tamer lpg nextflap aries}"
for pl in $PLANNERS; do for i in $(seq 1 30); do echo "$pl $i"; done; done \
  | xargs -P 2 -L 1 bash -c 'venv/bin/python run_one.py $0 $1 60' 2>&1 | tee -a run_all.log
