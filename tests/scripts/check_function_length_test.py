#!/usr/bin/env python3
"""Unit tests of scripts/check_function_length.py on sample C++ text."""

import contextlib
import io
import os
import sys
import tempfile
import textwrap
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'scripts'))
import check_function_length as cfl  # noqa: E402


def spans(text):
    """{name: (first line, length)} of the functions in text."""
    return {f.name: (f.first_line, f.length) for f in cfl.find_functions(textwrap.dedent(text))}


def body(lines):
    """A function body of `lines` statement lines."""
    return ''.join(f'  x += {i};\n' for i in range(lines))


class FindFunctionsTest(unittest.TestCase):

    def test_counts_from_signature_to_closing_brace(self):
        found = spans('int F(int x) {\n' + body(3) + '  return x;\n}\nint G() { return 1; }\n')
        self.assertEqual(found, {'F': (1, 6), 'G': (7, 1)})

    def test_multi_line_signature_and_template_line_count(self):
        found = spans("""\
                template <typename T>
                std::vector<T> Make(int a,
                                                        int b) {
                    return {};
                }
                """)
        self.assertEqual(found, {'Make': (1, 5)})

    def test_namespaces_classes_and_extern_c_are_not_functions(self):
        found = spans("""\
                namespace dpw {
                namespace {
                struct Point {
                    int x = 0;
                    int Sum() const { return x; }
                };
                }  // namespace
                extern "C" {
                void Cb(int) {}
                }
                class Box final : public Base {
                  public:
                    int Area() const noexcept {
                        return 1;
                    }
                    Box() = default;
                };
                enum class Kind : int { kA, kB };
                }  // namespace dpw
                """)
        self.assertEqual(found, {'Point::Sum': (5, 1), 'Cb': (9, 1), 'Box::Area': (13, 3)})

    def test_lambdas_and_blocks_count_within_their_function(self):
        found = spans("""\
                void Outer() {
                    auto f = [&](int a) {
                        if (a) {
                            return;
                        }
                    };
                    struct Local { int Get() { return 1; } };
                }
                void Next() {}
                """)
        self.assertEqual(found, {'Outer': (1, 8), 'Next': (9, 1)})

    def test_braces_in_strings_comments_and_literals_are_skipped(self):
        found = spans("""\
                const char* F() {
                    const char* s = "}}} \\" {";
                    char c = '}';
                    char d = '\\'';
                    // }
                    /* { */
                    const char* sql = R"sql(SELECT '}' FROM t WHERE x = ")" )sql";
                    const char* odd = R"x(a " } )x";
                    int n = 1'000; char e = '}';
                    return s;
                }
                #define OPEN {
                int G() { return 0; }
                """)
        self.assertEqual(found, {'F': (1, 11), 'G': (13, 1)})

    def test_constructor_initializer_lists_and_trailing_returns(self):
        found = spans("""\
                Foo::Foo(int a)
                        : a_{a},
                            b_(std::vector<int>{1, 2}),
                            c_{} {
                    Start();
                }
                auto Bar::Make() const -> std::map<int, int> {
                    return {};
                }
                bool Cmp::operator()(int a, int b) const { return a < b; }
                """)
        self.assertEqual(found, {
            'Foo::Foo': (1, 6),
            'Bar::Make': (7, 3),
            'Cmp::operator()': (10, 1)
        })

    def test_data_initializers_are_not_functions(self):
        found = spans("""\
                const std::vector<int> kList = {1, 2, 3};
                struct S {
                    int x_{0};
                    std::function<void()> cb_ = [] { Run(); };
                };
                const Table kTable[] = {
                    {"a", 1},
                };
                int H() { return 2; }
                """)
        self.assertEqual(found, {'H': (9, 1)})

    def test_a_lambda_at_namespace_scope_is_a_function(self):
        found = spans('const auto kTwice = [](int x) {\n  return 2 * x;\n};\n')
        self.assertEqual(found, {'kTwice(lambda)': (1, 3)})


class MainTest(unittest.TestCase):

    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.root = self.dir.name
        self.write('src/long.cc', 'int Long() {\n' + body(85) + '  return x;\n}\n')
        self.write('src/short.h', 'inline int Short() {\n' + body(10) + '  return 0;\n}\n')
        self.write('tests/t.cc', 'void Skipped() {\n' + body(200) + '}\n')
        self.write('build-x/gen.cc', 'void Built() {\n' + body(200) + '}\n')
        self.write('src/dpw.h', '// Generated by idlc\nvoid Gen() {\n' + body(200) + '}\n')

    def tearDown(self):
        self.dir.cleanup()

    def write(self, rel, text):
        path = os.path.join(self.root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, 'w', encoding='utf-8') as f:
            f.write(text)

    def run_main(self, *args):
        out = io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
            rc = cfl.main(['--root', self.root, *args])
        return rc, out.getvalue()

    def test_reports_a_function_over_the_limit_and_fails(self):
        rc, out = self.run_main()
        self.assertEqual(rc, 1)
        self.assertEqual(out, 'src/long.cc:1: Long is 88 lines (max 80)\n')

    def test_passes_under_a_higher_max(self):
        self.assertEqual(self.run_main('--max', '88'), (0, ''))

    def test_lists_the_longest(self):
        rc, out = self.run_main('--list', '2')
        self.assertEqual(rc, 1)
        self.assertEqual(out, '   88  src/long.cc:1: Long\n   13  src/short.h:1: Short\n')

    def test_allowances_pass_and_go_stale(self):
        self.write('allow.txt', '# pending\nsrc/long.cc Long  # issue 22\n')
        allow = os.path.join(self.root, 'allow.txt')
        self.assertEqual(self.run_main('--allow', allow), (0, ''))
        rc, out = self.run_main('--allow', allow, '--max', '90')
        self.assertEqual(rc, 1)
        self.assertIn('src/long.cc Long is no longer over 90 lines', out)


if __name__ == '__main__':
    unittest.main()
