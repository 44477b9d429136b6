"""Every example of README.md, extracted from the README and run as printed.

Which blocks are examples: every fenced block tagged ```sh, ```python or ```cpp, in README order,
except one that the line just before it marks `<!-- not an example: REASON -->` (the setup
commands themselves, and a server that runs until stopped). The ```sh and ```python blocks run one
after the other in one working directory, as a reader pastes them: the pipeline makes
`motions.mocap` and `walk.bvh`, the Python example reads them. The ```cpp block is the install
test's program: it must be tests/install/example.cc byte for byte (that test builds and runs it).

The README's paths are `../shared/data/...`: the working directory's parent holds `shared/data`,
a link to the shared data when present and otherwise a generated corpus laid out the same way
(files 006_01..., the hand joint named as the CMU iClone rig names it)."""

import os
import pathlib
import re
import shutil
import subprocess
import sys

import pytest

from conftest import shared_data

SOURCE = pathlib.Path(os.environ.get("MOCAPDB_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
BLOCK = re.compile(r"(?:^(<!-- not an example: [^\n]*-->)\n)?^```(\w+)\n(.*?)^```$", re.M | re.S)


def readme_blocks() -> list:
    """(language, text) of every example block of README.md, in order."""
    text = (SOURCE / "README.md").read_text()
    return [(language, body) for marker, language, body in BLOCK.findall(text)
            if language in ("sh", "python", "cpp") and not marker]


def _generated_data(root: pathlib.Path) -> None:
    """A generated corpus in the shared data's layout, under the names the README uses."""
    corpus = root / "corpus"
    subprocess.run([os.environ["MOCAPDB_BIN"], "generate", str(corpus), "--motions", "4",
                    "--frames", "300", "--seed", "3"], check=True, capture_output=True)
    bvh_dir = root / "data" / "bvh" / "cmu-iclone" / "006"
    eaf_dir = root / "data" / "annotations" / "cmu06" / "eaf"
    bvh_dir.mkdir(parents=True)
    eaf_dir.mkdir(parents=True)
    for number, bvh in enumerate(sorted(corpus.glob("*.bvh")), start=1):
        key = f"006_{number:02d}"
        text = re.sub(r"\bRightHand\b", "CC_Base_R_Hand", bvh.read_text())
        (bvh_dir / f"{key}.bvh").write_text(text)
        shutil.copy(bvh.with_suffix(".eaf"), eaf_dir / f"{key}.eaf")


@pytest.fixture()
def readme_dir(tmp_path) -> pathlib.Path:
    """A working directory whose ../shared/data is the shared data or a generated stand-in."""
    (tmp_path / "shared").mkdir()
    data = shared_data()
    if (data / "bvh" / "cmu-iclone" / "006").is_dir() and (data / "annotations").is_dir():
        (tmp_path / "shared" / "data").symlink_to(data.resolve())
    else:
        _generated_data(tmp_path / "shared")
    (tmp_path / "work").mkdir()
    return tmp_path / "work"


def test_the_readme_has_its_examples():
    languages = [language for language, _ in readme_blocks()]
    assert languages.count("cpp") == 1 and languages.count("python") == 1, languages
    assert "sh" in languages


def test_the_cpp_example_is_the_install_tests_program():
    [cpp] = [body for language, body in readme_blocks() if language == "cpp"]
    assert cpp == (SOURCE / "tests" / "install" / "example.cc").read_text()


def test_the_readme_examples_run_as_printed(readme_dir):
    environment = dict(os.environ)
    environment["PATH"] = f"{pathlib.Path(os.environ['MOCAPDB_BIN']).parent}:{environment['PATH']}"
    for number, (language, body) in enumerate(readme_blocks()):
        if language == "cpp":
            continue
        script = readme_dir / f"block{number}.{'py' if language == 'python' else 'sh'}"
        script.write_text(body)
        command = [sys.executable, script.name] if language == "python" else \
            ["bash", "-e", "-o", "pipefail", script.name]
        result = subprocess.run(command, cwd=readme_dir, env=environment, capture_output=True,
                                text=True, timeout=300)
        assert result.returncode == 0, f"README {language} block {number}:\n{body}\n{result.stderr}"
        if language == "python":
            _check_python_output(result.stdout, readme_dir)


def _check_python_output(stdout: str, directory: pathlib.Path) -> None:
    lines = stdout.splitlines()
    assert re.match(r"006_01 \d+ frames, \S+ bends up to \d+ deg$", lines[0]), lines
    assert re.match(r"\d+ hits, first: 006_\d+ \d+ \d+$", lines[1]), lines
    assert re.match(r"continue with 006_\d+ \d+ at DTW distance [\d.]+$", lines[2]), lines
    assert re.match(r"pose at 5 s \(wrapped\): \(\d+, 4\) root \[.+\]$", lines[3]), lines
    assert re.match(r"frames that continue frame 60: (006_\d+@\d+(, )?){3}$", lines[4]), lines
    assert re.match(r"\d+ windows of 60 frames; a batch of rotations: \(8, 60, \d+, 4\)$",
                    lines[5]), lines
    try:
        import matplotlib  # noqa: F401
        assert (directory / "knee.png").stat().st_size > 0
    except ImportError:
        assert lines[6] == "knee.png not written: matplotlib is not installed", lines
