"""The shell blocks of README.md and docs/*.md that a reader copies, run as written (or at a reduced
size the block's marker states) against the built program, so that a copied command cannot rot.

Every ```sh (or bash, shell) block has one marker on the line before its fence:

    <!-- runnable -->                           run as written
    <!-- runnable: dataset --samples 2 -->      run with these options on every `sm7sim dataset` of
                                                the block (an option the line has is replaced, one
                                                it lacks appended); `;` separates commands, as in
                                                <!-- runnable: paper --trials 1; run --trials 1 -->
    <!-- not runnable: why -->                  not run (root, a cluster, a display, the whole build)

A block runs under `bash -e -o pipefail` in a fresh scratch folder that looks like the repository's
root: every top-level entry of the source tree linked, build/ linked to the build tree, the build tree
first on PATH (so `sm7sim` alone is the built program), out/ empty. A failing block is reported as
FILE:LINE of its fence, with the command line that failed and its output.

    /usr/bin/python3 tests/docs/runnable_blocks.py --sm7sim build/sm7sim [FILE.md ...]"""

import argparse
import glob
import os
import re
import shlex
import subprocess
import sys
import tempfile
import time

SOURCE_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SHELL_LANGUAGES = {"sh", "bash", "shell"}
MARKER = re.compile(r"^\s*<!--\s*(runnable|not runnable)\s*(?::\s*(.*?))?\s*-->\s*$")
FENCE = re.compile(r"^\s*```(\S*)\s*$")
SM7SIM = re.compile(r"(?:^|(?<=[\s(]))((?:\S*/)?sm7sim)\s+(\S+)")


class Block:
    def __init__(self, path, line, text, marker, argument):
        self.path, self.line, self.text = path, line, text
        self.marker, self.argument = marker, argument  # marker: "runnable", "not runnable" or None

    def where(self):
        return f"{os.path.relpath(self.path, SOURCE_ROOT)}:{self.line}"


def documents(root=SOURCE_ROOT):
    """README.md and every page of docs/."""
    return [os.path.join(root, "README.md")] + sorted(glob.glob(os.path.join(root, "docs", "*.md")))


def shell_blocks(path):
    """Every shell block of a Markdown file, with the marker on the line before its fence."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    blocks, i = [], 0
    while i < len(lines):
        fence = FENCE.match(lines[i])
        if not fence:
            i += 1
            continue
        start, body = i, []
        i += 1
        while i < len(lines) and not re.match(r"^\s*```\s*$", lines[i]):
            body.append(lines[i])
            i += 1
        i += 1
        if fence.group(1) not in SHELL_LANGUAGES:
            continue
        marker = MARKER.match(lines[start - 1]) if start > 0 else None
        blocks.append(Block(path, start + 1, "\n".join(body), marker and marker.group(1),
                            marker and marker.group(2)))
    return blocks


def overrides(argument):
    """'paper --trials 1; run --trials 1' -> {'paper': [('--trials', '1')], 'run': [...]}."""
    result = {}
    for part in (argument or "").split(";"):
        words = shlex.split(part)
        if not words:
            continue
        command, options = words[0], words[1:]
        if command.startswith("-") or not options:
            raise ValueError(f"'{part.strip()}': expected COMMAND --option value ...")
        pairs = []
        while options:
            if not options[0].startswith("--") or len(options) < 2:
                raise ValueError(f"'{part.strip()}': expected --option value pairs after {command}")
            pairs.append((options[0], options[1]))
            options = options[2:]
        result.setdefault(command, []).extend(pairs)
    return result


def _split_unquoted(text, separators):
    """Pieces of text and the separators between them, the separators only outside quotes; a '#'
    that starts a word outside quotes begins a comment that runs to the end."""
    pieces, quote, i, start = [], None, 0, 0
    while i < len(text):
        c = text[i]
        if quote:
            if c == quote:
                quote = None
            elif c == "\\" and quote == '"':
                i += 1
        elif c in "'\"":
            quote = c
        elif c == "\\":
            i += 1
        elif c == "#" and (i == 0 or text[i - 1].isspace()):
            pieces.append(text[start:i])
            pieces.append(text[i:])  # the comment
            return pieces
        else:
            for s in separators:
                if text.startswith(s, i):
                    pieces.extend([text[start:i], s])
                    i += len(s)
                    start = i
                    break
            else:
                i += 1
                continue
            continue
        i += 1
    pieces.append(text[start:])
    return pieces


def reduce_command(line, table):
    """One logical command line with the block's options put on each sm7sim command it names."""
    pieces = _split_unquoted(line, ["&&", "||", ";", "|"])
    out = []
    for piece in pieces:
        match = SM7SIM.search(piece)
        if piece.startswith("#") or not match or match.group(2) not in table:
            out.append(piece)
            continue
        body, trail = piece.rstrip(), piece[len(piece.rstrip()):]
        for option, value in table[match.group(2)]:
            given = re.compile(r"(?<=\s)" + re.escape(option) + r"(?:\s+|=)(?:\"[^\"]*\"|'[^']*'|\S+)")
            replacement = f"{option} {shlex.quote(value)}"
            if given.search(body):
                body = given.sub(lambda _: replacement, body, count=1)
            else:
                body += " " + replacement
        out.append(body + trail)
    return "".join(out)


def reduced_script(block):
    """The block's text with its marker's options applied, one logical line (joined at a trailing
    backslash) at a time; the line numbers stay those of the block."""
    table = overrides(block.argument)
    if not table:
        return block.text
    lines, out, pending = block.text.split("\n"), [], []
    for line in lines:
        pending.append(line)
        if line.endswith("\\"):
            continue
        parts = [p[:-1].rstrip() if p.endswith("\\") else p for p in pending]
        joined = " ".join([parts[0]] + [p.lstrip() for p in parts[1:]])
        # the logical line on its first physical line, blank lines after it keep the numbering.
        out.append(reduce_command(joined, table))
        out.extend([""] * (len(pending) - 1))
        pending = []
    out.extend(pending)
    return "\n".join(out)


def scratch_root(build_dir):
    """A fresh folder laid out like the repository's root, build/ the build tree."""
    root = tempfile.mkdtemp(prefix="sm7-docs-")
    for name in os.listdir(SOURCE_ROOT):
        if name.startswith(".") or name.startswith("build") or name == "out":
            continue
        os.symlink(os.path.join(SOURCE_ROOT, name), os.path.join(root, name))
    os.symlink(build_dir, os.path.join(root, "build"))
    return root


def run_block(block, build_dir, timeout_s):
    """(ok, message) for one runnable block."""
    script = reduced_script(block)
    root = scratch_root(build_dir)
    env = dict(os.environ, PATH=build_dir + os.pathsep + os.environ.get("PATH", ""))
    # the failing line's number in the block, on stderr; the trap is line 1, the block from line 2.
    text = "trap 'echo \"runnable-block-failed-at $((LINENO - 1))\" >&2' ERR\n" + script + "\n"
    start = time.monotonic()
    try:
        done = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", text], cwd=root, env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              timeout=timeout_s)
    except subprocess.TimeoutExpired as e:
        return False, f"{block.where()}: timed out after {timeout_s} s\n{e.output or ''}"
    finally:
        subprocess.run(["rm", "-rf", root], check=False)
    took = time.monotonic() - start
    if done.returncode == 0:
        return True, f"{block.where()}: ok in {took:.1f} s"
    failed = re.findall(r"runnable-block-failed-at (\d+)", done.stdout)
    line = block.line + int(failed[-1]) if failed else block.line
    command = script.split("\n")[line - block.line - 1] if failed else script
    output = re.sub(r"runnable-block-failed-at \d+\n?", "", done.stdout)
    return False, (f"{os.path.relpath(block.path, SOURCE_ROOT)}:{line}: exit {done.returncode}: "
                   f"{command.strip()}\n{output}")


def check_markers(blocks):
    """A message per shell block without a valid marker."""
    problems = []
    for b in blocks:
        if b.marker is None:
            problems.append(f"{b.where()}: a shell block without a marker (expected <!-- runnable -->, "
                            f"<!-- runnable: COMMAND --option value -->, or <!-- not runnable: why -->)")
        elif b.marker == "not runnable" and not b.argument:
            problems.append(f"{b.where()}: <!-- not runnable --> without the reason")
        elif b.marker == "runnable":
            try:
                overrides(b.argument)
            except ValueError as e:
                problems.append(f"{b.where()}: {e}")
    return problems


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sm7sim", required=True, help="the built program (its folder is build/)")
    parser.add_argument("--timeout", type=float, default=300, help="seconds per block")
    parser.add_argument("files", nargs="*", help="Markdown files (default README.md, docs/*.md)")
    args = parser.parse_args(argv)
    build_dir = os.path.dirname(os.path.abspath(args.sm7sim))
    blocks = [b for f in (args.files or documents()) for b in shell_blocks(f)]
    problems = check_markers(blocks)
    failures = 0
    for block in blocks:
        if block.marker != "runnable":
            continue
        ok, message = run_block(block, build_dir, args.timeout)
        print(message, flush=True)
        failures += not ok
    for p in problems:
        print(p)
    runnable = sum(b.marker == "runnable" for b in blocks)
    print(f"{runnable} runnable blocks of {len(blocks)}: {failures} failed, "
          f"{len(problems)} marker problems")
    return 1 if failures or problems else 0


if __name__ == "__main__":
    sys.exit(main())
