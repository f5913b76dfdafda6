"""The runner of the docs' shell blocks (runnable_blocks.py): every shell block of README.md and docs/
carries a marker; the markers' options land on the commands they name; a failing block is reported
with its file and line. No sm7sim needed: the blocks run here are plain shell."""

import os
import sys

import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import runnable_blocks as rb  # noqa: E402


def test_every_shell_block_of_the_docs_is_marked():
    blocks = [b for f in rb.documents() for b in rb.shell_blocks(f)]
    assert len(blocks) >= 10
    assert rb.check_markers(blocks) == []
    assert sum(b.marker == "runnable" for b in blocks) >= 6


def test_a_block_without_a_marker_or_a_reason_is_a_problem(tmp_path):
    doc = tmp_path / "page.md"
    doc.write_text("text\n\n```sh\necho 1\n```\n<!-- not runnable -->\n```bash\necho 2\n```\n"
                   "<!-- runnable: --trials 1 -->\n```sh\necho 3\n```\n```python\nprint(4)\n```\n")
    problems = rb.check_markers(rb.shell_blocks(str(doc)))
    assert len(problems) == 3
    assert "page.md:3: a shell block without a marker" in problems[0]
    assert "page.md:7: <!-- not runnable --> without the reason" in problems[1]
    assert "page.md:11:" in problems[2] and "expected COMMAND" in problems[2]


@pytest.mark.parametrize("line, expected", [
    # an option given is replaced, one not given appended; only on the commands named.
    ("build/sm7sim run a.yaml --trials 3 -o out/a --jobs 2",
     "build/sm7sim run a.yaml --trials 1 -o out/a --jobs 2"),
    ("build/sm7sim run a.yaml -o out/a", "build/sm7sim run a.yaml -o out/a --trials 1"),
    ("sm7sim paper -o out/p --trials=7", "sm7sim paper -o out/p --trials 1"),
    ("build/sm7sim dataset d.yaml -o out/d --samples 5   # a quick look",
     "build/sm7sim dataset d.yaml -o out/d --samples 2   # a quick look"),
    ("build/sm7sim dataset d.yaml -o out/d  # comment",
     "build/sm7sim dataset d.yaml -o out/d --samples 2  # comment"),
    ("build/sm7sim dataset-merge a b -o out/m", "build/sm7sim dataset-merge a b -o out/m"),
    ("cp a b && build/sm7sim run b -o o | tee log",
     "cp a b && build/sm7sim run b -o o --trials 1 | tee log"),
    ("echo 'sm7sim run # x' && sm7sim render s.yaml --step 3 -o o",
     "echo 'sm7sim run # x' && sm7sim render s.yaml --step 3 -o o"),
])
def test_the_markers_options_land_on_the_commands_they_name(line, expected):
    table = rb.overrides("run --trials 1; paper --trials 1; dataset --samples 2")
    assert rb.reduce_command(line, table) == expected


def test_a_continued_line_is_reduced_whole_and_keeps_the_line_numbers(tmp_path):
    block = rb.Block(str(tmp_path / "p.md"), 5,
                     "build/sm7sim compare --paper --methods a,b \\\n  --trials 5 -o out/c\necho next",
                     "runnable", "compare --trials 1 --methods a")
    lines = rb.reduced_script(block).split("\n")
    assert lines == ["build/sm7sim compare --paper --methods a --trials 1 -o out/c", "", "echo next"]


def test_a_failing_block_fails_naming_its_file_and_line(tmp_path):
    doc = tmp_path / "page.md"
    doc.write_text("# a page\n\n<!-- runnable -->\n```sh\necho fine\nls no-such-file\necho never\n```\n")
    [block] = rb.shell_blocks(str(doc))
    ok, message = rb.run_block(block, str(tmp_path), timeout_s=30)
    assert not ok
    # the fence is line 4, the failing command line 6.
    assert message.startswith(f"{os.path.relpath(doc, rb.SOURCE_ROOT)}:6: exit 2: ls no-such-file")
    assert "fine" in message and "never" not in message


def test_a_block_runs_in_a_scratch_copy_of_the_root_with_build_on_path(tmp_path):
    build = tmp_path / "build"
    build.mkdir()
    (build / "sm7sim").write_text("#!/bin/sh\necho built \"$@\"\n")
    (build / "sm7sim").chmod(0o755)
    doc = tmp_path / "page.md"
    doc.write_text("<!-- runnable -->\n```sh\ntest -f scenes/paper/no_obstacle.yaml\ntest ! -e out\n"
                   "sm7sim run x | grep -q 'built run x'\nbuild/sm7sim render | grep -q built\n```\n")
    [block] = rb.shell_blocks(str(doc))
    ok, message = rb.run_block(block, str(build), timeout_s=30)
    assert ok, message
