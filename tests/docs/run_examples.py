"""Every example in README.md and docs/*.md, run as written (Rust's doctests, for this project).

usage: run_examples.py SOURCE_DIR BUILD_DIR PYTHON [FILE.md ...]

Each Markdown file's fenced examples run in order in one scratch folder of their own, which
is not the repository's root: its build/ is the build folder, scenarios/ a copy of the
repository's, tests/fixtures/ and examples/ the repository's. What an example may need
beside that (a run folder, a log) an earlier example of the same file makes.

What a block is, by its info string and the comment on the line before its fence:
- ```sh and ```python run (sh under bash -euo pipefail, python with PYTHON and
  MPLBACKEND=Agg, with build/python on the path); a non-zero exit fails the file;
- ```json and ```yaml must say what they are:
    <!-- example: scenario [like FILE] -->  simulated (like FILE: its metrics.json figures must be FILE's)
    <!-- example: track -->                 laid out by `magnav track info`
    <!-- example: file PATH -->             equal, as JSON, to PATH in the repository
    <!-- example: sweep in DIR -->          run by `magnav sweep` from scenarios/DIR
- <!-- example: not run: REASON --> before any block: left out, with the reason (none empty);
- <!-- example: prints --> before a ```text block: each of its lines must appear in the output
  of the example above it;
- <!-- example: writes PATH ... --> before a runnable block: those files must exist after it.
Any other block (```text, no info string) is not an example.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

FENCE = re.compile(r"^```(\S*)\s*$")
MARKER = re.compile(r"^<!--\s*example:\s*(.*?)\s*-->\s*$")


class Example:
    def __init__(self, path, line, lang, text, marker):
        self.path, self.line, self.lang, self.text, self.marker = path, line, lang, text, marker

    def where(self):
        return f"{self.path}:{self.line}"


def examples_of(path, rel):
    """The fenced blocks of a Markdown file with the marker before each (or None)."""
    lines = open(path, encoding="utf-8").read().split("\n")
    out, i = [], 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        j = i + 1
        while j < len(lines) and not lines[j].startswith("```"):
            j += 1
        if j == len(lines):
            raise SystemExit(f"{rel}:{i + 1}: a code fence that never closes")
        prev = lines[i - 1] if i > 0 else ""
        mk = MARKER.match(prev)
        out.append(Example(rel, i + 1, m.group(1), "\n".join(lines[i + 1:j]) + "\n", mk.group(1) if mk else None))
        i = j + 1
    return out


def scratch_folder(src, build):
    work = tempfile.mkdtemp(prefix="magnav-docs-")
    os.symlink(build, os.path.join(work, "build"))
    shutil.copytree(os.path.join(src, "scenarios"), os.path.join(work, "scenarios"))
    os.makedirs(os.path.join(work, "tests"))
    os.symlink(os.path.join(src, "tests", "fixtures"), os.path.join(work, "tests", "fixtures"))
    os.symlink(os.path.join(src, "examples"), os.path.join(work, "examples"))
    return work


def run(cmd, cwd, env, input_text=None):
    r = subprocess.run(cmd, cwd=cwd, env=env, input=input_text, text=True, capture_output=True)
    return r.returncode, r.stdout + r.stderr


def magnav(args, cwd, env):
    return run([os.path.join(cwd, "build", "magnav")] + args, cwd, env)


def check_json_example(ex, work, src, env, failures):
    """A JSON or YAML block: what its marker says it is, held to that."""
    kind = ex.marker or ""
    if kind.startswith("not run:"):
        return None
    try:
        doc = json.loads(ex.text) if ex.lang == "json" else None
    except json.JSONDecodeError as e:
        failures.append(f"{ex.where()}: not JSON: {e}")
        return None
    if kind.startswith("file "):
        want = os.path.join(src, kind[5:].strip())
        if not os.path.exists(want):
            failures.append(f"{ex.where()}: {kind[5:].strip()}: no such file in the repository")
        elif json.load(open(want, encoding="utf-8")) != doc:
            failures.append(f"{ex.where()}: differs from {kind[5:].strip()}")
        return None
    if kind == "track":
        path = os.path.join(work, "scenarios", "tracks", f"doc-example-{ex.line}.json")
        open(path, "w").write(ex.text)
        code, out = magnav(["track", "info", path], work, env)
        if code:
            failures.append(f"{ex.where()}: magnav track info refuses it: {out.strip()}")
        return out
    if kind.startswith("scenario"):
        path = os.path.join(work, "scenarios", f"doc-example-{ex.line}.json")
        open(path, "w").write(ex.text)
        code, out = magnav(["simulate", path, "--out", f"doc-example-{ex.line}"], work, env)
        if code:
            failures.append(f"{ex.where()}: magnav simulate refuses it: {out.strip()}")
            return out
        like = kind[len("scenario"):].strip()
        if like.startswith("like "):
            twin = like[5:].strip()
            code, twin_out = magnav(["simulate", twin, "--out", f"doc-example-{ex.line}-twin"], work, env)
            if code:
                failures.append(f"{ex.where()}: {twin}: {twin_out.strip()}")
                return out
            figures = [json.load(open(os.path.join(work, d, "metrics.json"))) for d in
                       (f"doc-example-{ex.line}", f"doc-example-{ex.line}-twin")]
            for m in figures:  # where each was written and what it was read from
                m.pop("inputs", None), m["simulation"].pop("scenario", None), m.pop("name", None)
            if figures[0] != figures[1]:
                failures.append(f"{ex.where()}: runs otherwise than {twin}, which it says it is")
        return out
    if kind.startswith("sweep in "):
        folder = os.path.join(work, "scenarios", kind[len("sweep in "):].strip())
        os.makedirs(folder, exist_ok=True)
        path = os.path.join(folder, f"doc-example-{ex.line}.json")
        open(path, "w").write(ex.text)
        code, out = magnav(["sweep", path, "--out", f"doc-example-{ex.line}"], work, env)
        if code:
            failures.append(f"{ex.where()}: magnav sweep refuses it: {out.strip()}")
        return out
    failures.append(f"{ex.where()}: a {ex.lang} block says neither what it is nor why it is not run "
                    "(<!-- example: scenario|track|file PATH|sweep in DIR|not run: REASON -->)")
    return None


def run_file(rel, src, build, python, env, failures):
    examples = examples_of(os.path.join(src, rel), rel)
    work = scratch_folder(src, build)
    ran = 0
    try:
        last_output = ""
        for ex in examples:
            marker = ex.marker or ""
            if marker.startswith("not run:"):
                if not marker[len("not run:"):].strip():
                    failures.append(f"{ex.where()}: 'not run' without a reason")
                continue
            if marker == "prints":
                if ex.lang != "text":
                    failures.append(f"{ex.where()}: a 'prints' block is ```text")
                for want in ex.text.strip().split("\n"):
                    if want.strip() and want.strip() not in last_output:
                        failures.append(f"{ex.where()}: the example above does not print \"{want.strip()}\"")
                continue
            if ex.lang in ("json", "yaml"):
                out = check_json_example(ex, work, src, env, failures)
                ran += 1
                last_output = out or ""
                continue
            if ex.lang not in ("sh", "python"):
                continue
            if ex.lang == "sh":
                code, out = run(["bash", "-euo", "pipefail", "-c", ex.text], work, env)
            else:
                code, out = run([python, "-"], work, env, ex.text)
            ran += 1
            last_output = out
            if code:
                tail = "\n    ".join(out.strip().split("\n")[-6:])
                failures.append(f"{ex.where()}: exits {code}, run from a scratch folder:\n    {tail}")
                continue
            if marker.startswith("writes "):
                for f in marker[len("writes "):].split():
                    if not os.path.exists(os.path.join(work, f)):
                        failures.append(f"{ex.where()}: writes no {f}")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return ran


def main():
    if len(sys.argv) < 4:
        raise SystemExit(__doc__)
    src, build, python = (os.path.abspath(a) if i < 2 else a for i, a in enumerate(sys.argv[1:4]))
    files = sys.argv[4:] or ["README.md"] + sorted("docs/" + f for f in os.listdir(os.path.join(src, "docs")) if f.endswith(".md"))
    bindir = tempfile.mkdtemp(prefix="magnav-docs-bin-")
    os.symlink(python, os.path.join(bindir, "python3"))  # the interpreter the package was built for
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=os.path.join(build, "python"),
               PATH=bindir + os.pathsep + os.environ.get("PATH", ""))
    failures, ran = [], 0
    try:
        for rel in files:
            n = run_file(rel, src, build, python, env, failures)
            print(f"docs: {rel}: {n} examples run", flush=True)
            ran += n
    finally:
        shutil.rmtree(bindir, ignore_errors=True)
    for f in failures:
        print("FAIL " + f)
    print(f"docs: {ran} examples run, {len(failures)} failed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
