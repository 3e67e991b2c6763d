#!/usr/bin/env python3
"""Tests of scripts/check_doc_paths.py on a small repository made in a temporary folder."""

import contextlib
import io
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_doc_paths  # noqa: E402

README = """# Sample
See `coordinator/store/schema.cc`, [the notes](docs/notes.md) and `common/job_id`.
Gone: `coordinator/scheduler.cc`, [old](docs/old.md), `worker/{job,gone}/runner.h`.
Outputs and user files: `build/coordinator/dpw-coordinator`, `out/fig1.csv`, `my_spec.toml`.
Not paths: `--db results.db`, `a/b` ratios, <https://example.org/x.md>.
```sh
bash bench/bench_sweep.sh build --runs 1
bash bench/bench_missing.sh build
```
"""

NOTES = """# Notes
Beside me: [readme](../README.md), [gone](../GONE.md), `schema.cc`, `nowhere.cc`.
"""

PYTHON = '''"""Module docstring naming coordinator/store/schema.cc and coordinator/stats.cc."""

x = "coordinator/not_a_comment.cc"  # a comment naming coordinator/gone.cc
'''


class CheckDocPathsTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = self.tmp.name
        for path, text in {
            "README.md": README,
            "docs/notes.md": NOTES,
            "python/pkg/mod.py": PYTHON,
            "coordinator/store/schema.cc": "",
            "common/job_id.h": "",
            "worker/job/runner.h": "",
            "bench/bench_sweep.sh": "",
        }.items():
            full = os.path.join(self.root, path)
            os.makedirs(os.path.dirname(full), exist_ok=True)
            with open(full, "w", encoding="utf-8") as f:
                f.write(text)

    def tearDown(self):
        self.tmp.cleanup()

    def test_reports_exactly_the_missing_paths(self):
        lines = check_doc_paths.check(self.root)
        self.assertEqual(sorted(lines), sorted([
            "README.md:3: coordinator/scheduler.cc does not exist",
            "README.md:3: docs/old.md does not exist",
            "README.md:3: worker/{job,gone}/runner.h does not exist",
            "README.md:8: bench/bench_missing.sh does not exist",
            "docs/notes.md:2: ../GONE.md does not exist",
            "docs/notes.md:2: nowhere.cc does not exist",
            "python/pkg/mod.py:1: coordinator/stats.cc does not exist",
            "python/pkg/mod.py:3: coordinator/gone.cc does not exist",
        ]))

    def test_main_fails_then_passes_once_fixed(self):
        with contextlib.redirect_stdout(io.StringIO()), \
                contextlib.redirect_stderr(io.StringIO()):
            self.assertEqual(check_doc_paths.main(["check", self.root]), 1)
            for path in ("README.md", "docs/notes.md", "python/pkg/mod.py"):
                os.remove(os.path.join(self.root, path))
            self.assertEqual(check_doc_paths.main(["check", self.root]), 0)


if __name__ == "__main__":
    unittest.main()
