#!/usr/bin/env python3
"""Unit tests of scripts/check_dds_includes.py on a sample tree."""

import unittest

from scratch_repo import ScratchRepoTest
import check_dds_includes as cdi  # noqa: E402


class CheckDdsIncludesTest(ScratchRepoTest):

    def setUp(self):
        super().setUp()
        self.write('idl/protocol.h', '#include <dds/dds.h>\n')
        self.write('idl/dds_config.h', '#include <string>\n')
        self.write('svc/edge.h', '#include "idl/protocol.h"\n')
        self.write('svc/mid.h', '#include "edge.h"  // from its own folder\n')
        self.write('svc/runner.h', '#include "idl/dds_config.h"\n#include "svc/runner.h"\n')
        self.write('cmd/clean.cc', '#include "svc/runner.h"\n// #include "idl/protocol.h"? no\n')
        self.write('cmd/dirty.cc', '#include "svc/mid.h"\n')
        self.write('cmd/direct.cc', '#include  <dds/ddsi/q_thread.h>\n')

    def run_main(self, *paths):
        return self.run_check(cdi.main, *paths)

    def test_a_clean_closure_passes(self):
        self.assertEqual(self.run_main('cmd/clean.cc', 'svc/runner.h'), (0, ''))

    def test_reports_each_chain_to_a_dds_header(self):
        rc, out = self.run_main('cmd')
        self.assertEqual(rc, 1)
        self.assertEqual(
                out, 'cmd/direct.cc -> dds/ddsi/q_thread.h\n'
                'cmd/dirty.cc -> svc/mid.h -> svc/edge.h -> idl/protocol.h\n')

    def test_no_file_to_check_fails(self):
        self.assertEqual(self.run_main('nowhere')[0], 1)


if __name__ == '__main__':
    unittest.main()
