#!/usr/bin/env python3
"""Fails naming every repository path a doc names that does not exist.

Reads README.md, docs/*.md (backticked spans, fenced code blocks and link targets) and
the comments and docstrings of python/**/*.py; a word there is a repository path when it
holds a `/` and starts with a top folder of the repository, or ends in a source
extension (`.cc`, `.h`, `.md`, ...). Each must exist (relative to the repository root or
to the doc's own folder; a bare file name anywhere in the tree); outputs and user files
(`build/...`, `out/...`, ALLOWED below) are left alone.

Usage: scripts/check_doc_paths.py [REPO_ROOT]   (default: this script's repository)
Exit status: 0 when every path exists, 1 otherwise (one line per missing path).
"""

import ast
import fnmatch
import glob
import io
import os
import re
import sys
import tokenize

# Extensions that make a word a path even without a top folder.
SOURCE_EXTENSIONS = (".cc", ".h", ".c", ".md", ".py", ".sh", ".idl", ".cmake", ".js",
                     ".html", ".css", ".toml", ".txt")
# Bare names (no `/`) count only with these: a `spec.toml` or `notes.txt` in prose is
# the user's file, not the repository's.
BARE_EXTENSIONS = (".cc", ".h", ".c", ".md", ".py", ".sh", ".idl", ".cmake", ".js")
# Paths that are outputs, user files or examples of them, never in the repository.
ALLOWED = (
    "build*", "out/*", "runs/*", "results/*", "/*", "~/*", "./*", "$*",
    "*/CMakeCache.txt", "my_*", "my-*", "*/my_*", "*NAME*", "*PATH*", "*DIR*",
    "../lib/", "docker/.env", "libjs-*",
)
FOLDERS_NOT_TOP = ("build", ".git")
# Where a span of words is cut into words (not at a comma inside `{a,b}`).
SPLIT = re.compile(r"[\s;=()\[\]<>\"'|`]+|,(?![^{}]*\})")
INLINE_CODE = re.compile(r"(?<!`)`([^`\n]+)`(?!`)")
LINK_TARGET = re.compile(r"\]\(([^)\s]+)\)")
FENCE = re.compile(r"^\s*(```|~~~)")


def top_folders(root):
    """The repository's top folders (what a path with a `/` may start with)."""
    return {
        name for name in os.listdir(root)
        if os.path.isdir(os.path.join(root, name)) and not name.startswith(".")
        and not name.startswith(FOLDERS_NOT_TOP)
    }


def markdown_spans(text):
    """(line number, span) of every backticked span, fenced line and link target."""
    spans = []
    fenced = False
    for number, line in enumerate(text.splitlines(), 1):
        if FENCE.match(line):
            fenced = not fenced
            continue
        if fenced:
            spans.append((number, line))
            continue
        spans.extend((number, m.group(1)) for m in INLINE_CODE.finditer(line))
        spans.extend((number, "link:" + m.group(1)) for m in LINK_TARGET.finditer(line))
    return spans


def python_spans(text):
    """(line number, text) of every comment and docstring of a Python source."""
    spans = []
    for token in tokenize.generate_tokens(io.StringIO(text).readline):
        if token.type == tokenize.COMMENT:
            spans.append((token.start[0], token.string))
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef,
                             ast.AsyncFunctionDef)):
            doc = ast.get_docstring(node, clean=False)
            if doc and node.body:
                first = node.body[0].lineno
                spans.extend((first + i, line) for i, line in enumerate(doc.splitlines()))
    return spans


def clean_word(word):
    """The word without trailing punctuation, a `:line` suffix or an `#anchor`."""
    word = word.split("#", 1)[0]
    word = re.sub(r":\d+(-\d+)?$", "", word)
    word = word.rstrip(".:,;!?*…")
    return word.lstrip("*")


def is_path(word, tops):
    """Whether a word names a repository path."""
    if "://" in word or word.startswith("-") or "=" in word:
        return False
    if "/" in word:
        first = word.lstrip("./").split("/", 1)[0]
        return first in tops or word.startswith("../") or word.endswith(SOURCE_EXTENSIONS)
    return word.endswith(BARE_EXTENSIONS) and re.match(r"^[\w.{},*-]+$", word) is not None


def expand_braces(word):
    """`a/{b,c}.h` → [`a/b.h`, `a/c.h`] (one level, possibly several groups)."""
    m = re.search(r"\{([^{}]*)\}", word)
    if not m:
        return [word]
    out = []
    for choice in m.group(1).split(","):
        out.extend(expand_braces(word[:m.start()] + choice + word[m.end():]))
    return out


def exists(path, root, base, names):
    """Whether path exists from the root or from the doc's folder (a bare name: anywhere)."""
    if "/" not in path.rstrip("/"):
        if any(ch in path for ch in "*?"):
            return any(fnmatch.fnmatch(n, path) for n in names)
        if path in names:
            return True
    for start in (root, base):
        full = os.path.normpath(os.path.join(start, path))
        if any(ch in path for ch in "*?"):
            if glob.glob(full):
                return True
        elif any(os.path.exists(full + ext) for ext in ("", ".h", ".cc")):
            return True  # `common/job_id` names job_id.h and job_id.cc
    return False


def allowed(path):
    """Whether path is an output, a user file or a placeholder (ALLOWED)."""
    return any(fnmatch.fnmatch(path, pattern) for pattern in ALLOWED)


def missing_paths(spans, root, base, tops, names):
    """(line, path) of every path in spans that does not exist."""
    missing = []
    for number, span in spans:
        link = span.startswith("link:")
        words = [span[5:]] if link else SPLIT.split(span)
        for raw in words:
            if link and (raw.startswith(("#", "mailto:")) or "://" in raw):
                continue
            word = clean_word(raw)
            if not word or not (link or is_path(word, tops)) or allowed(word):
                continue
            if not all(exists(p, root, base, names) for p in expand_braces(word)):
                missing.append((number, word))
    return missing


def doc_files(root):
    """README.md, docs/*.md and python/**/*.py under root."""
    files = [os.path.join(root, "README.md")]
    files += sorted(glob.glob(os.path.join(root, "docs", "*.md")))
    files += sorted(glob.glob(os.path.join(root, "python", "**", "*.py"), recursive=True))
    return [f for f in files if os.path.isfile(f)]


def file_names(root):
    """The names of every file and folder under root (build folders and .git apart)."""
    names = set()
    for folder, dirs, files in os.walk(root):
        dirs[:] = [d for d in dirs if not d.startswith(FOLDERS_NOT_TOP)]
        names.update(dirs)
        names.update(files)
    return names


def check(root):
    """Every missing path of root's docs, as `file:line: path` lines."""
    tops = top_folders(root)
    names = file_names(root)
    lines = []
    for path in doc_files(root):
        with open(path, encoding="utf-8") as f:
            text = f.read()
        spans = python_spans(text) if path.endswith(".py") else markdown_spans(text)
        base = os.path.dirname(path)
        for number, word in missing_paths(spans, root, base, tops, names):
            lines.append("%s:%d: %s does not exist" % (os.path.relpath(path, root), number, word))
    return lines


def main(argv):
    """Prints each missing path; returns 1 if there is one."""
    root = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    lines = check(os.path.abspath(root))
    for line in lines:
        print(line)
    if lines:
        print("%d doc path(s) that do not exist (scripts/check_doc_paths.py)" % len(lines),
              file=sys.stderr)
    return 1 if lines else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
