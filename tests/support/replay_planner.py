"""An external planner that replays a plan paperpath printed (`plan --json`):
each sheet on the same lanes, engines and feed time. Used by
tests/ipc_external.rs to check that the external path verifies an imported
machine's plans by the same (the domain's) rules as the built-in planner's."""
import json
import sys

plan = json.load(open(sys.argv[1]))
by = {(p["job"], p["page"]): p for p in plan["per_sheet"]}
hello = None


def lanes_of(p):
    """The lanes through the plan's modules whose lengths match its waypoints."""
    mods, wps = p["route"], p["waypoints"]
    lanes, ports = hello["lanes"], hello["ports"]

    def walk(i, port):
        if i == len(mods):
            return [] if ports[port]["kind"] == "tray" else None
        for lane in lanes:
            start = port is None and ports[lane["from"]]["kind"] == "source"
            if lane["module"] == mods[i] and (start or lane["from"] == port):
                if abs(wps[i + 1][1] - wps[i][1] - lane["length_m"]) < 1e-6:
                    rest = walk(i + 1, lane["to"])
                    if rest is not None:
                        return [lane["index"]] + rest
        return None

    return walk(0, None)


for line in sys.stdin:
    if not line.strip():
        continue
    m = json.loads(line)
    if m["type"] == "hello":
        hello = m
        print(json.dumps({"type": "ready", "protocol": 1}), flush=True)
    elif m["type"] == "plan":
        p = by[(m["job_id"], m["page"])]
        answer = {"type": "plan", "lanes": lanes_of(p), "engines": p["engines"],
                  "feed_s": max(p["feed_s"], m["earliest_s"])}
        print(json.dumps(answer), flush=True)
    elif m["type"] == "bye":
        break
