"""A test case over a scratch repository in a temporary folder, for the unit tests of the
repository's checks (scripts/check_*.py): files written into it, a check's main() run on it
with its output captured."""

import contextlib
import io
import os
import sys
import tempfile
import unittest

# The checks under test are imported from scripts/ by their module names.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'scripts'))


class ScratchRepoTest(unittest.TestCase):
    """setUp makes an empty repository at self.root; tearDown removes it."""

    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.root = self.dir.name

    def tearDown(self):
        self.dir.cleanup()

    def write(self, rel, text):
        """Writes `text` to `rel` (folders made as needed) in the scratch repository."""
        path = os.path.join(self.root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, 'w', encoding='utf-8') as f:
            f.write(text)

    def run_check(self, main, *args):
        """Returns (exit code, stdout) of `main(['--root', root, *args])`, stderr dropped."""
        out = io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
            rc = main(['--root', self.root, *args])
        return rc, out.getvalue()
