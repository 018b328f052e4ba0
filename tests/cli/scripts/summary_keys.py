#!/usr/bin/python3
"""summary_keys.py SUSP CASE WORKDIR EXPECT_GAP [--set k=v ...]: run CASE and check summary.json
(issue 10 item 11): diagnostics.min_gap is present (a number when EXPECT_GAP = number, JSON null
when EXPECT_GAP = null: fewer than two particles); solver.solves counts every mobility solve
(equals timers.mobility.count, > 0); the step timer holds everything in the steps
(timers.step.seconds >= timers.mobility.seconds); no phase is timed twice under two names
(no "channel.X" beside "fcm.channel.X", no "X" beside "fcm.X")."""
import json
import os
import shutil
import subprocess
import sys

susp, case, work, expect = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
r = subprocess.run([susp, "run", case, "--out", work] + sys.argv[5:], capture_output=True,
                   text=True)
if r.returncode != 0:
    print(r.stderr)
    sys.exit(1)
s = json.load(open(os.path.join(work, "summary.json")))
errors = []
d = s.get("diagnostics", {})
if "min_gap" not in d:
    errors.append("diagnostics.min_gap missing")
elif expect == "null" and d["min_gap"] is not None:
    errors.append("diagnostics.min_gap = %r, expected null" % d["min_gap"])
elif expect == "number" and not isinstance(d["min_gap"], float):
    errors.append("diagnostics.min_gap = %r, expected a number" % d["min_gap"])
t = s["timers"]
MOB = "backend.mobility"  # the front end times every backend call (common/backend.h)
solves, mob = s["solver"]["solves"], t[MOB]["count"]
if solves <= 0 or solves != mob:
    errors.append("solver.solves = %d, mobility solves timed: %d" % (solves, mob))
if t["step"]["seconds"] < t[MOB]["seconds"]:
    errors.append("timers.step %.4g s < timers.mobility %.4g s"
                  % (t["step"]["seconds"], t[MOB]["seconds"]))
for name in t:
    for twin in ("fcm." + name, "fcm.channel." + name[len("channel."):]):
        if twin != name and twin in t and (name.startswith("channel.") or "fcm." + name == twin):
            errors.append("timer '%s' also appears as '%s'" % (name, twin))
if errors:
    print("summary_keys: FAIL: " + "; ".join(errors))
    print(json.dumps(s, indent=1))
    sys.exit(1)
print("summary_keys: OK: min_gap %r, %d solves, step %.3g s >= mobility %.3g s"
      % (d["min_gap"], solves, t["step"]["seconds"], t[MOB]["seconds"]))
