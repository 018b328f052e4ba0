"""check_state.py RUNDIR [--expect-exit N]: the checkpoint in RUNDIR is a clean state of its case
(finite, every particle inside the walls, no pair closer than a_i + a_j, minimum image in the
periodic directions) and summary.json agrees (exit code, steps counted). Prints the controller's
counts."""
import json
import sys

import h5py
import numpy as np

run = sys.argv[1]
want_exit = int(sys.argv[3]) if len(sys.argv) > 3 and sys.argv[2] == "--expect-exit" else 0
f = h5py.File(f"{run}/checkpoint.h5", "r")
pos = np.asarray(f["state/pos"])
radius = np.asarray(f["case/radius"])
length = np.asarray(f["case/domain_length"])
channel = int(np.asarray(f["case/domain_kind"])) == 1  # SUSP_DOMAIN_CHANNEL (common/domain.h)
assert np.all(np.isfinite(pos)), "checkpoint holds non-finite positions"
if channel:
    y = pos[:, 1]
    assert np.all(y >= radius) and np.all(y <= length[1] - radius), \
        f"a particle is through a wall: min h - a = {np.min(np.minimum(y - radius, length[1] - y - radius))}"
periodic = np.array([True, not channel, True])
worst = np.inf
for i in range(len(pos)):
    d = pos[i + 1:] - pos[i]
    d[:, periodic] -= length[periodic] * np.round(d[:, periodic] / length[periodic])
    if len(d):
        gap = np.linalg.norm(d, axis=1) - radius[i] - radius[i + 1:]
        worst = min(worst, gap.min())
assert worst >= 0.0, f"checkpoint holds an overlapping pair: gap {worst}"
s = json.load(open(f"{run}/summary.json"))
assert s["run"]["exit_code"] == want_exit, f"summary exit code {s['run']['exit_code']}"
acc, rej = s["run"]["steps_accepted"], s["run"]["steps_rejected"]
assert acc == int(np.asarray(f["state/accepted"])) and rej == int(np.asarray(f["state/rejected"]))
print(f"clean state: step {s['run']['last_step']}, t = {s['run']['time']}, {len(pos)} particles, "
      f"min gap {worst:.4g}, sub-steps {acc} accepted / {rej} rejected, dt now {s['run']['dt_last']}")
