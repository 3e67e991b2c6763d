#!/usr/bin/env python3
"""Checks that files include no DDS header, directly or through the project's headers.

Usage: check_dds_includes.py [--root DIR] [PATH...]

The DDS types stay at each role's edge (docs/design.md §2): the sweep runner's header and
the coordinator's commands must not see them. For each *.cc and *.h under the PATHs
(default: coordinator/service/sweep_runner.h and coordinator/commands/) this follows every
#include "..." that resolves to a file of the project (from the repository root, then from
the including file's folder) and reports each path by which a DDS header is reached:
<dds/...> or "dds/...", idl/protocol.h and the generated idl/dpw.h. Exits 1 if any is.
Standard library only.
"""

import argparse
import os
import re
import sys

DEFAULT_PATHS = ('coordinator/service/sweep_runner.h', 'coordinator/commands')
DDS_HEADERS = ('idl/protocol.h', 'idl/dpw.h', 'dpw.h')
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.MULTILINE)


def is_dds(name):
    """Whether an included name is a DDS header."""
    return name.startswith('dds/') or name in DDS_HEADERS


def includes(root, rel):
    """The (name, project file or None) of each #include of the file rel."""
    with open(os.path.join(root, rel), encoding='utf-8', errors='replace') as f:
        text = f.read()
    found = []
    for quote, name in INCLUDE.findall(text):
        target = None
        if quote == '"':
            for base in ('', os.path.dirname(rel)):
                candidate = os.path.normpath(os.path.join(base, name))
                if os.path.isfile(os.path.join(root, candidate)):
                    target = candidate
                    break
        found.append((name, target))
    return found


def dds_chains(root, rel):
    """Each include chain from rel to a DDS header, as a list of names (depth first)."""
    chains, seen = [], set()

    def visit(path, chain):
        for name, target in includes(root, path):
            if is_dds(name):
                chains.append(chain + [name])
            elif target and target not in seen:
                seen.add(target)
                visit(target, chain + [target])

    seen.add(rel)
    visit(rel, [rel])
    return chains


def checked_files(root, paths):
    """The C++ files under the paths, relative to root, sorted."""
    found = []
    for p in paths:
        full = os.path.join(root, p)
        if os.path.isfile(full):
            found.append(p)
        for dirpath, _, filenames in os.walk(full):
            found.extend(
                    os.path.relpath(os.path.join(dirpath, f), root) for f in filenames
                    if f.endswith(('.cc', '.h')))
    return sorted(set(found))


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('paths', nargs='*', help='files or folders, from the root')
    parser.add_argument('--root',
                        default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                        help='the repository (default: this script\'s)')
    args = parser.parse_args(argv)
    files = checked_files(args.root, args.paths or DEFAULT_PATHS)
    if not files:
        print('no C++ file under ' + ' '.join(args.paths or DEFAULT_PATHS), file=sys.stderr)
        return 1
    bad = 0
    for rel in files:
        for chain in dds_chains(args.root, rel):
            print(' -> '.join(chain))
            bad += 1
    if bad:
        print(f'{bad} include path(s) reach a DDS header', file=sys.stderr)
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
