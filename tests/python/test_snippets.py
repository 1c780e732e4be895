"""Every command that README.md and docs/**/*.md show as runnable is run, as rustdoc runs examples.

The convention of the pages:
- a fenced block with the info string `sh` holds shell commands, run by this test with
  `bash -euo pipefail` from the repository root;
- a `python` block is a script, run with .venv's python from the repository root;
- every other info string (`text` for output and listings, `console`, `c`, `toml`, `xml`, ...)
  is never run, and a fence must name one: an unnamed fence, or a name that could be either
  (`bash`, `shell`, `py`, ...), fails `test_every_block_is_classified`;
- `<!-- not run: <why> -->` on the line directly before an `sh` or `python` fence exempts that
  block; the reason must be given, and a marker anywhere else fails.

The blocks of a page run in its order, so a block may use what an earlier one made (docs/compat.md
reads what its `make compat` wrote). A snippet runs as in a shell where the user has built the project: `target/release` (where
`crf` is built, docs/cli.md) leads PATH, the venv is not activated (a page says `.venv/bin/...`),
and the variables of an enclosing make are dropped. A snippet fails when it exits non-zero, when it outruns its timeout,
when it leaves the work tree different (`git status`: an untracked file, a modified tracked
file), so a page cannot tell users to do something that dirties the clone (results/, fmu/ and
target/ are where output goes), and when it changes the built FMUs the tests after it use.
"""

import hashlib
import os
import re
import signal
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PY = ROOT / ".venv" / "bin" / "python"
TIMEOUT = 300  # seconds per block; the whole set is meant to stay within about two minutes

RUN = {"sh", "python"}
# Info strings that could be taken for a command to run: a page must say `sh` or `python` (and
# run it), or `text`/`console` (and not).
AMBIGUOUS = {"", "bash", "shell", "zsh", "ksh", "shell-session", "sh-session", "shellsession",
             "py", "py3", "python3", "ipython"}
MARKER = re.compile(r"^\s*<!--\s*not run:(?P<why>.*?)-->\s*$")
MARKER_START = re.compile(r"<!--\s*not\s+run\b", re.IGNORECASE)
FENCE = re.compile(r"^(?P<indent>[ \t]*)(?P<fence>`{3,}|~{3,})(?P<info>.*)$")


def pages():
    """README.md and every Markdown page under docs/, found afresh on each run."""
    return [ROOT / "README.md"] + sorted((ROOT / "docs").rglob("*.md"))


def rel(path):
    return path.relative_to(ROOT).as_posix()


def blocks(text):
    """The fenced code blocks of a Markdown text, in order, as dicts.

    Each has `line` (1-based, the opening fence), `info` (the info string's first word,
    lower case), `code` (the body, the fence's indentation removed), `marker` (the reason of a
    `not run` marker on the line before the fence, or None) and `closed`.
    """
    lines = text.splitlines()
    out, i = [], 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m or (m.group("fence")[0] == "`" and "`" in m.group("info")):
            i += 1
            continue
        indent, fence = m.group("indent"), m.group("fence")
        words = m.group("info").strip().split()
        marker = MARKER.match(lines[i - 1]) if i > 0 else None
        block = {"line": i + 1, "info": words[0].lower() if words else "",
                 "marker": marker.group("why").strip() if marker else None, "closed": False}
        body, i = [], i + 1
        while i < len(lines):
            close = FENCE.match(lines[i])
            if (close and close.group("fence")[0] == fence[0]
                    and len(close.group("fence")) >= len(fence) and not close.group("info").strip()):
                block["closed"] = True
                i += 1
                break
            line = lines[i]
            body.append(line[len(indent):] if line.startswith(indent) else line.lstrip())
            i += 1
        block["code"] = "\n".join(body) + "\n"
        out.append(block)
    return out


def markers(text):
    """(line, reason or None, the next line) of every `not run` marker in a text."""
    lines = text.splitlines()
    found = []
    for n, line in enumerate(lines):
        if MARKER_START.search(line):
            m = MARKER.match(line)
            nxt = lines[n + 1] if n + 1 < len(lines) else ""
            found.append((n + 1, m.group("why").strip() if m else None, nxt))
    return found


def snippets():
    """pytest params: every `sh` and `python` block of every page, id page:line."""
    params = []
    for page in pages():
        for b in blocks(page.read_text(encoding="utf-8")):
            if b["info"] not in RUN:
                continue
            pid = f"{rel(page)}:{b['line']}"
            marks = [pytest.mark.skip(reason=f"not run: {b['marker']}")] if b["marker"] else []
            params.append(pytest.param(b["info"], b["code"], id=pid, marks=marks))
    return params


def tree_state():
    """What `git status` shows of the work tree, with the content hash of each path it lists."""
    out = subprocess.run(["git", "status", "--porcelain=v1", "-z", "--untracked-files=all"],
                         cwd=ROOT, check=True, capture_output=True).stdout.decode()
    state, entries = {}, iter(out.split("\0"))
    for entry in entries:
        if not entry:
            continue
        if entry[0] in "RC":  # a rename or copy: the source path follows as its own entry
            next(entries, None)
        path = ROOT / entry[3:]
        digest = hashlib.sha256(path.read_bytes()).hexdigest() if path.is_file() else None
        state[entry[3:]] = (entry[:2], digest)
    return state


def built_fmus():
    """Each built FMU and SSP under fmu/ with its members (name, CRC-32, size), which the later
    tests rely on; zip timestamps are left out, so an identical rebuild compares equal."""
    state = {}
    for path in sorted((ROOT / "fmu").rglob("*")):
        if path.suffix in (".fmu", ".ssp") and path.is_file():
            with zipfile.ZipFile(path) as z:
                state[rel(path)] = sorted((i.filename, i.CRC, i.file_size) for i in z.infolist())
    return state


def snippet_env():
    drop = ("MAKEFLAGS", "MFLAGS", "MAKELEVEL", "MAKEOVERRIDES", "PYTHONPATH", "VIRTUAL_ENV")
    env = {k: v for k, v in os.environ.items() if k not in drop}
    venv_bin = str(ROOT / ".venv" / "bin")
    path = [p for p in env.get("PATH", os.defpath).split(os.pathsep) if p != venv_bin]
    env["PATH"] = os.pathsep.join([str(ROOT / "target" / "release"), *path])
    return env


def outputs(code):
    """The folders under results/ a snippet names as its output (`--out DIR`, `out="DIR"`)."""
    return {m for m in re.findall(r"""(?:--out\s+|out=["'])(results/[\w.-]+)""", code)
            if ".." not in m}


@pytest.fixture(scope="module", autouse=True)
def fresh_outputs():
    """The snippets' output folders start empty, as in a fresh clone: a campaign resumes from
    its folder and refuses one written by another build of the library, rightly, which would
    make a second run of the tests depend on the first."""
    for param in snippets():
        for folder in outputs(param.values[1]):
            if (ROOT / folder).is_dir():
                shutil.rmtree(ROOT / folder)
    yield


def test_outputs_are_read_from_the_snippet():
    code = 'campaign.run(16, 42, out="results/c")\ncrf campaign --out results/campaign --only 1'
    assert outputs(code) == {"results/c", "results/campaign"}
    assert outputs('out="results/../x"') == set()


@pytest.mark.parametrize("info, code", snippets())
def test_snippet(info, code, tmp_path):
    script = tmp_path / ("snippet.sh" if info == "sh" else "snippet.py")
    script.write_text(code, encoding="utf-8")
    cmd = ["bash", "-euo", "pipefail", str(script)] if info == "sh" else [str(PY), str(script)]
    tree, fmus = tree_state(), built_fmus()
    # A session of its own, so a timeout ends what the snippet started (make, cargo, ...) too.
    p = subprocess.Popen(cmd, cwd=ROOT, env=snippet_env(), stdin=subprocess.DEVNULL,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         start_new_session=True)
    try:
        out, err = p.communicate(timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.communicate()
        pytest.fail(f"the snippet ran over {TIMEOUT} s:\n{code}")
    assert p.returncode == 0, (f"the snippet exited with status {p.returncode}:\n{code}\n"
                               f"--- stdout\n{out[-4000:]}\n--- stderr\n{err[-4000:]}")
    after = tree_state()
    changed = sorted(p for p in set(tree) | set(after) if tree.get(p) != after.get(p))
    assert not changed, (f"the snippet left the work tree changed (write output under results/ "
                         f"or another ignored folder): {changed}\n{code}")
    now = built_fmus()
    replaced = sorted(p for p in set(fmus) | set(now) if fmus.get(p) != now.get(p))
    assert not replaced, (f"the snippet changed the built FMUs that later tests use: {replaced}"
                          f"\n{code}")


def test_every_block_is_classified():
    """Every fence names what it holds; none is unclosed or in an info string that could be a
    command not run (`bash`, `shell`, an empty one, ...)."""
    bad = []
    for page in pages():
        for b in blocks(page.read_text(encoding="utf-8")):
            where = f"{rel(page)}:{b['line']}"
            if not b["closed"]:
                bad.append(f"{where}: the block is not closed")
            if b["info"] in AMBIGUOUS:
                bad.append(f"{where}: info string {b['info'] or '(none)'!r}: say `sh` or `python` "
                           f"(run by this test) or `text`, `console`, ... (not run)")
    assert not bad, "\n".join(bad)


def test_not_run_markers_have_a_reason_and_a_runnable_block():
    bad = []
    for page in pages():
        text = page.read_text(encoding="utf-8")
        for line, why, nxt in markers(text):
            where = f"{rel(page)}:{line}"
            if why is None:
                bad.append(f"{where}: write the marker as `<!-- not run: <why> -->` on a line of "
                           f"its own")
            elif not why:
                bad.append(f"{where}: the `not run` marker gives no reason")
            m = FENCE.match(nxt)
            info = m.group("info").strip().split()[0].lower() if m and m.group("info").strip() else ""
            if not m or info not in RUN:
                bad.append(f"{where}: a `not run` marker must directly precede an `sh` or "
                           f"`python` fence, not {nxt.strip()!r}")
    assert not bad, "\n".join(bad)


def test_the_pages_have_runnable_blocks():
    """The glob finds the pages, and most runnable blocks are run, not marked."""
    runnable = [p for p in snippets()]
    run = [p for p in runnable if not p.marks]
    assert len(pages()) > 10 and (ROOT / "README.md") in pages()
    assert len(run) > len(runnable) / 2, f"only {len(run)} of {len(runnable)} blocks are run"


SAMPLE = """\
Intro.

```sh
echo one
```

<!-- not run: needs a GUI -->
```python
import tkinter
```

- a list item:

  ````text
  ```sh
  not a fence inside
  ```
  ````

~~~
bare
~~~

<!-- not run: -->
```sh
true
```

<!-- not run: before prose -->
Some prose.
"""


def test_the_parser():
    bs = blocks(SAMPLE)
    assert [(b["line"], b["info"], b["marker"]) for b in bs] == [
        (3, "sh", None), (8, "python", "needs a GUI"), (14, "text", None), (20, "", None),
        (25, "sh", "")]
    assert bs[0]["code"] == "echo one\n"
    assert bs[2]["code"] == "```sh\nnot a fence inside\n```\n"
    assert all(b["closed"] for b in bs)
    assert blocks("```sh\necho\n")[0]["closed"] is False
    assert [(n, why) for n, why, _ in markers(SAMPLE)] == [(7, "needs a GUI"), (24, ""),
                                                            (29, "before prose")]
