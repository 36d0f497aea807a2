"""Many processes sharing one fresh cache: all of them synthesizing the same solver (and another one)
at once succeed, and get the same answers; nobody reads a half-written file or loses a rename race."""
import json
import os
import subprocess
import sys
import textwrap
import threading
from pathlib import Path

from kinlog.base import atomic

from conftest import DATA

WORKER = textwrap.dedent("""
    import json, sys
    import numpy as np
    import kinlog
    s = kinlog.synthesize(sys.argv[1], query=sys.argv[2])
    q = np.linspace(-1, 1, len(s.joints))
    args = {name: q for name in s.inputs}
    print(json.dumps({k: v.tolist() for k, v in s(**args).items()}))
""")


def test_processes_synthesizing_at_once_on_one_fresh_cache(tmp_path):
    env = dict(os.environ, KINLOG_CACHE=str(tmp_path / "cache"))
    jobs = [("rnea" if k % 3 else "fpk") for k in range(8)]
    procs = [subprocess.Popen([sys.executable, "-c", WORKER, str(DATA / "gen3.urdf"), query], env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for query in jobs]
    results = {}
    for query, p in zip(jobs, procs):
        out, err = p.communicate(timeout=900)
        assert p.returncode == 0, f"a {query} worker failed:\n{err[-3000:]}"
        results.setdefault(query, set()).add(out)
    assert all(len(answers) == 1 for answers in results.values()), "workers disagree"
    solvers = tmp_path / "cache" / "solvers"
    entries = [d for d in solvers.iterdir() if not d.name.startswith(".")]
    assert len(entries) == 2                      # one entry per solver, nothing left half-made
    assert not [d for d in solvers.iterdir() if d.name.startswith(".")]
    assert not [d for d in (tmp_path / "cache" / "inputs").iterdir() if d.name.startswith(".")]


def test_publish_entry_keeps_the_first_and_discards_the_rest(tmp_path):
    target = tmp_path / "entry"
    winners = []

    def publish(k):
        tmp = atomic.private_dir(target)
        (tmp / "who").write_text(str(k))
        atomic.publish_entry(tmp, target)
        winners.append((target / "who").read_text())

    threads = [threading.Thread(target=publish, args=(k,)) for k in range(16)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(set(winners)) == 1                  # everyone sees the same, whole entry
    assert sorted(p.name for p in tmp_path.iterdir()) == ["entry"]


def test_write_file_is_whole_or_absent_for_concurrent_readers(tmp_path):
    path = tmp_path / "entry.json"
    stop = threading.Event()
    seen = []

    def read():
        while not stop.is_set():
            try:
                seen.append(json.loads(path.read_text())["n"])
            except FileNotFoundError:
                pass

    reader = threading.Thread(target=read)
    reader.start()
    for k in range(300):
        atomic.write_file(path, json.dumps({"n": k, "pad": "x" * 20000}))
    stop.set()
    reader.join()
    assert seen and all(isinstance(n, int) for n in seen)
    assert [p.name for p in Path(tmp_path).iterdir()] == ["entry.json"]
