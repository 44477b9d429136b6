"""bench/report.py on the committed bench/results writes the committed bench/REPORT.md again:
every section, generated or hand-written, in the same order and byte for byte, apart from the
sections listed in STALE. Standard library only, like the report; run by ctest
(tests/CMakeLists.txt) or alone: python3 tests/bench/report_test.py"""

import difflib
import pathlib
import shutil
import subprocess
import sys
import tempfile
import unittest

BENCH = pathlib.Path(__file__).resolve().parents[2] / "bench"
sys.path.insert(0, str(BENCH))

from reporting.merge import level2_chunks  # noqa: E402
from reporting.text import fragments  # noqa: E402

# Sections of the committed REPORT.md that report.py does not write again from the committed
# results, and why. A full bench/run regenerates them and empties this list.
STALE = {
    "## Machine": "later partial runs (BaseX, pose search, sample_bench) added their load "
                  "averages to bench/results after the table was written",
    "## Figure 4: FullAccess get time over joints x frames":
        "its 4000 x 38 row is paper_targets_bench's (the later file wins on a name both "
        "programs write), rerun after the section was written",
    "## Table 1 in an XML database: BaseX against the phase index":
        "blank lines around the 100,000 and 1,000,000 phases subsection, placed by hand",
    "## Scale: 100 to 100,000 motions": "a hand-written rerun of the warm cells inside it",
    "## Python: the database as numpy arrays (issue 16)":
        "it holds a later, annotated run than bench/results/python_bench.md",
}


def write_report(previous):
    """REPORT.md as report.py writes it from a copy of bench/ (results and code), starting from
    `previous` as the existing report."""
    with tempfile.TemporaryDirectory() as tmp:
        copy = pathlib.Path(tmp) / "bench"
        copy.mkdir()
        shutil.copy(BENCH / "report.py", copy)
        shutil.copytree(BENCH / "reporting", copy / "reporting",
                        ignore=shutil.ignore_patterns("__pycache__"))
        shutil.copytree(BENCH / "results", copy / "results")
        (copy / "REPORT.md").write_text(previous)
        subprocess.run([sys.executable, str(copy / "report.py")], check=True,
                       capture_output=True, text=True)
        return (copy / "REPORT.md").read_text()


class ReportTest(unittest.TestCase):
    def test_writes_every_committed_section_again(self):
        committed = (BENCH / "REPORT.md").read_text()
        written = write_report(committed)
        committed_sections = level2_chunks(committed)
        written_sections = level2_chunks(written)
        self.assertEqual([h for h, _ in written_sections], [h for h, _ in committed_sections])
        for (heading, text), (_, expected) in zip(written_sections, committed_sections):
            if heading in STALE:
                continue
            with self.subTest(section=heading):
                diff = "".join(difflib.unified_diff(expected.splitlines(True),
                                                    text.splitlines(True), "committed",
                                                    "written", n=1))
                self.assertEqual(text, expected, f"{heading}:\n{diff[:3000]}")

    def test_stale_sections_are_in_the_report(self):
        headings = {h for h, _ in level2_chunks((BENCH / "REPORT.md").read_text())}
        self.assertLessEqual(set(STALE), headings)


class FragmentsTest(unittest.TestCase):
    def fragments_of(self, text):
        with tempfile.NamedTemporaryFile("w", suffix=".md", delete=False) as f:
            f.write(text)
        self.addCleanup(pathlib.Path(f.name).unlink)
        return f.name, fragments(f.name)

    def test_fragment_keeps_its_blank_lines_verbatim(self):
        _, texts = self.fragments_of("<!-- a -->\n## A\n\none\n\n<!-- b -->\ntwo {x}\n")
        self.assertEqual(texts, {"a": "## A\n\none\n\n", "b": "two {x}\n"})

    def test_text_before_the_first_marker_is_an_error_naming_the_file(self):
        with self.assertRaisesRegex(ValueError, r"\.md:1: text before the first"):
            self.fragments_of("stray\n<!-- a -->\ntext\n")

    def test_a_fragment_marked_twice_is_an_error(self):
        with self.assertRaisesRegex(ValueError, r"<!-- a --> marked twice"):
            self.fragments_of("<!-- a -->\none\n<!-- a -->\ntwo\n")


if __name__ == "__main__":
    unittest.main()
