#!/usr/bin/python3
"""SIGKILL test for run.h5 (issue 10 item 6, docs/output.md "Surviving a kill").

kill_output.py SUSP CASE WORKDIR [KILLS] [SEED]

Runs CASE (one frame per step, a progress line per step) once to the end as the reference,
then KILLS times (default 5) again with time.steps raised 100-fold (the frames of the steps
both runs reach are the same), each killed with SIGKILL after a random delay (seeded, uniform
over 10-95 % of the reference's wall time). A kill before run.h5 exists (in set-up, no frame
proven) is reported and skipped; at least one kill must land after a frame. After each kill run.h5 must open with plain h5py,
hold every frame the progress log proves was written (the log's last "step s/" means frames
0..s-1 were output before that line), and every frame it lists must equal the reference's
frame bit for bit (all datasets), as must /particles/step, /particles/time and every
diagnostic row. Exit 0 on success, 1 with a message otherwise.
"""
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np


def fail(msg):
    print("kill_output: FAIL: " + msg)
    sys.exit(1)


def read_run(path):
    """Every dataset of run.h5 as {path: array}; raises if the file or an object is torn."""
    data = {}

    def walk(group, prefix):  # follows the external links to the frame files, as readers do
        for key in group:
            obj = group[key]
            if isinstance(obj, h5py.Dataset):
                data[prefix + key] = obj[()]
            else:
                walk(obj, prefix + key + "/")

    with h5py.File(path, "r") as f:
        walk(f, "/")
    return data


def main():
    susp, case, work = sys.argv[1:4]
    kills = int(sys.argv[4]) if len(sys.argv) > 4 else 5
    seed = int(sys.argv[5]) if len(sys.argv) > 5 else 10
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    ref_dir = os.path.join(work, "ref")
    t0 = time.monotonic()
    r = subprocess.run([susp, "run", case, "--out", ref_dir], capture_output=True, text=True)
    wall = time.monotonic() - t0
    if r.returncode != 0:
        fail("reference run exited %d:\n%s" % (r.returncode, r.stderr))
    ref = read_run(os.path.join(ref_dir, "run.h5"))
    nref = len(ref["/particles/step"])
    rng = random.Random(seed)
    checked = []
    for k in range(kills):
        out = os.path.join(work, "kill%d" % k)
        log_path = os.path.join(work, "kill%d.log" % k)
        delay = rng.uniform(0.1, 0.95) * wall
        with open(log_path, "w") as log:
            p = subprocess.Popen([susp, "run", case, "--out", out, "--set",
                                  "time.steps=%d" % (100 * (nref - 1))], stdout=log, stderr=log)
            time.sleep(delay)
            if p.poll() is not None:
                fail("run %d finished before its kill at %.2f s (reference took %.2f s)"
                     % (k, delay, wall))
            p.send_signal(signal.SIGKILL)
            p.wait()
        steps = re.findall(r"step (\d+)/", open(log_path).read())
        proven = int(steps[-1]) if steps else 0  # frames 0..proven-1 were written
        if proven == 0 and not os.path.exists(os.path.join(out, "run.h5")):
            print("kill %d at %.2f s: before run.h5 was created (set-up)" % (k, delay))
            checked.append((delay, 0, 0))
            continue
        try:
            got = read_run(os.path.join(out, "run.h5"))
        except Exception as e:  # h5py raises OSError/KeyError/RuntimeError on torn files
            fail("kill %d at %.2f s (after step %d): run.h5 does not open/read: %s"
                 % (k, delay, proven, e))
        nf = len(got.get("/particles/step", []))
        frames = sorted(n for n in got if re.match(r"/particles/frame_\d+/position$", n))
        if nf < proven or len(frames) < proven:
            fail("kill %d: %d frames (%d groups) in run.h5, the log proves %d were written"
                 % (k, nf, len(frames), proven))
        for name, val in got.items():
            if name not in ref:  # a frame past the reference's last: opened and read only
                if not re.match(r"/particles/frame_\d+/", name):
                    fail("kill %d: %s is not in the reference run" % (k, name))
                continue
            want = ref[name]
            if val.shape != want.shape:  # a time series: compare the rows both runs have
                if val.shape[1:] != want.shape[1:]:
                    fail("kill %d: %s has shape %s, reference %s" % (k, name, val.shape,
                                                                     want.shape))
                m = min(len(val), len(want))
                val, want = val[:m], want[:m]
            if name.startswith("/meta/"):
                continue  # the resolved case text names the output directory
            if val.dtype.kind in "fiu" and not np.array_equal(val, want):
                fail("kill %d: %s differs from the reference" % (k, name))
        checked.append((delay, proven, nf))
        print("kill %d at %.2f s: log proves %d frames, run.h5 holds %d, all equal to the "
              "reference" % (k, delay, proven, nf))
    if all(nf == 0 for _, _, nf in checked):
        fail("no kill landed after the first frame: the test proved nothing")
    print("kill_output: OK (%d kills, reference %d frames in %.2f s)" % (kills, nref, wall))


main()
