"""The module under threads (issue 29): first calls from many threads at once do not deadlock,
and results stay whole while other threads refresh and another process commits."""

import os
import shutil
import subprocess
import sys
import textwrap
import threading

import mocapdb

FIRST_CALLS = textwrap.dedent("""
    import sys, threading
    import mocapdb
    db = mocapdb.open(sys.argv[1])
    keys = db.keys()
    threads = [threading.Thread(target=lambda key=key: db[key].get()) for key in keys * 4]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    print("joined", len(threads))
""")


def test_first_calls_from_many_threads_do_not_deadlock(db_path):
    """numpy not imported first: each thread's first array is the module's first use of numpy's
    API. A liveness check: the timeout only turns a hang into a failure."""
    child = subprocess.run([sys.executable, "-c", FIRST_CALLS, str(db_path)],
                           capture_output=True, text=True, timeout=120)
    assert child.returncode == 0, child.stderr
    assert child.stdout.startswith("joined ")


def long_key_database(directory, corpus):
    """The corpus under keys longer than std::string's inline buffer: a key that outlives its
    index is then freed heap memory, which reads as garbage rather than as the old key."""
    sources = directory / "long"
    sources.mkdir()
    for bvh in sorted(corpus.glob("*.bvh")):
        shutil.copy(bvh, sources / f"a_motion_under_a_rather_long_key_{bvh.stem}.bvh")
    path = directory / "long.mocap"
    with mocapdb.open(path, writable=True) as db:
        mocapdb.import_bvh(db, sources)
    return path


def test_match_keys_stay_valid_while_others_refresh_and_a_process_commits(tmp_path, corpus):
    path = long_key_database(tmp_path, corpus)
    db = mocapdb.open(path)
    keys = set(db.keys())
    current = (sorted(keys)[0], 60)
    seen = []
    wrong = []

    def match():
        for _ in range(150):
            try:
                found = [(m.key, m.frame) for m in db.match(after=current, k=10_000)]
            except UnicodeDecodeError as error:  # a key whose bytes were freed
                wrong.append(repr(error))
                continue
            seen.append(len(found))
            wrong.extend(key for key, _ in found if key not in keys)

    def refresh():
        for _ in range(300):
            db.refresh()

    def commit():
        cli = os.environ["MOCAPDB_BIN"]
        for layout in ("joint", "full", "frame:64", "full"):
            subprocess.run([cli, "relayout", str(path), layout], check=True, capture_output=True)
            subprocess.run([cli, "compact", str(path)], check=True, capture_output=True)

    threads = [threading.Thread(target=match) for _ in range(4)]
    threads += [threading.Thread(target=refresh) for _ in range(2)]
    threads.append(threading.Thread(target=commit))
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    db.close()
    assert wrong == []
    assert len(seen) == 4 * 150 and min(seen) > 0
