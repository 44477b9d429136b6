"""The README's Python example, run as written on the generated database."""

import os
import pathlib
import re
import subprocess
import sys

import mocapdb


def readme_example() -> str:
    readme = pathlib.Path(os.environ.get("MOCAPDB_SOURCE_DIR",
                                         pathlib.Path(__file__).parents[2])) / "README.md"
    section = readme.read_text().split("\n## Python\n", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert len(blocks) == 1, "the Python section has one example"
    return blocks[0]


def test_readme_example_runs(tmp_path, corpus):
    with mocapdb.open(tmp_path / "motions.mocap", writable=True) as db:
        mocapdb.import_bvh(db, corpus)
        mocapdb.annotate(db, corpus)
    (tmp_path / "example.py").write_text(readme_example())
    result = subprocess.run([sys.executable, "example.py"], cwd=tmp_path, capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert re.match(r"synth_\d+ 300 frames, knee bends up to \d+ deg", lines[0])
    assert re.match(r"\d+ hits, first: synth_\d+ \d+ \d+", lines[1])
    assert re.match(r"continue with synth_\d+ \d+ at DTW distance [\d.]+", lines[2])
    assert re.match(r"pose at 5 s \(wrapped\): \(31, 4\) root \[.+\]", lines[3])
    assert re.match(r"frames that continue frame 60: (synth_\d+@\d+(, )?){3}$", lines[4])
    try:
        import matplotlib  # noqa: F401
        assert (tmp_path / "knee.png").stat().st_size > 0
    except ImportError:
        pass
