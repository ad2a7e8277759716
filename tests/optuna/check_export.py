"""Optuna's reading of `catcher study export-optuna` (tests/scale_out.rs runs it).

    python check_export.py OPTUNA.db STUDY EXPECTED_JSON

EXPECTED_JSON: {"front": [design indices on catcher's feasible Pareto front],
"params": [[design_index, [[path, value], ...]], ...]}. Exit 0 when
optuna.load_study sees the same trials, parameter values and best trials.
"""
import json
import math
import sys

import optuna

db, name, expected = sys.argv[1], sys.argv[2], json.loads(sys.argv[3])
optuna.logging.set_verbosity(optuna.logging.WARNING)
study = optuna.load_study(study_name=name, storage=f"sqlite:///{db}")
trials = study.get_trials(deepcopy=False)
print(f"optuna {optuna.__version__} sees {len(trials)} trials, directions {[d.name for d in study.directions]}")
print(f"optuna sees {len(trials)} trials")
assert len(trials) == len(expected["params"]), (len(trials), len(expected["params"]))
by_index = {t.user_attrs["design_index"]: t for t in trials}
for index, params in expected["params"]:
    t = by_index[index]
    assert t.state == optuna.trial.TrialState.COMPLETE, (index, t.state)
    assert sorted(t.params) == sorted(path for path, _ in params), (index, t.params, params)
    for path, value in params:
        got = t.params[path]
        if isinstance(value, str):
            # A categorical variable: Optuna gives back the choice itself.
            assert got == value and value in t.distributions[path].choices, (index, path, got, value)
            continue
        assert math.isclose(got, value, rel_tol=1e-12), (index, path, got, value)
        assert t.distributions[path].low <= got <= t.distributions[path].high
best = sorted(t.user_attrs["design_index"] for t in study.best_trials)
print(f"best trials (designs): {best}; catcher's front: {sorted(expected['front'])}")
assert best == sorted(expected["front"]), (best, expected["front"])
print("ok")

# optuna-dashboard, where installed, serves the same study.
try:
    import optuna_dashboard  # noqa: F401
except ImportError:
    print("optuna-dashboard not installed: its check is skipped")
    sys.exit(0)
import os
import socket
import subprocess
import time
import urllib.request

with socket.socket() as s:
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
exe = os.path.join(os.path.dirname(sys.executable), "optuna-dashboard")
server = subprocess.Popen([exe, f"sqlite:///{db}", "--host", "127.0.0.1", "--port", str(port)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
try:
    for _ in range(100):
        try:
            summaries = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/api/studies"))
            break
        except OSError:
            time.sleep(0.1)
    else:
        raise SystemExit("optuna-dashboard did not answer")
    sid = next(s["study_id"] for s in summaries["study_summaries"] if s["study_name"] == name)
    detail = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/api/studies/{sid}"))
    shown = len(detail["trials"])
    print(f"optuna-dashboard shows study {name} with {shown} trials")
    assert shown == len(expected["params"]), shown
finally:
    server.terminate()
    server.wait()
