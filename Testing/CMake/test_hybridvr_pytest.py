"""Tests of the suite's own verdicts: hybridvr_pytest.py (a skip is reported as a skip, a failure
can never become one) and the properties ctest gives every test of this build."""
import json
import os
import subprocess
import sys
import textwrap

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
RUNNER = os.path.join(HERE, "hybridvr_pytest.py")

CASES = {
    # name: (source of the test file, expected exit code of the runner)
    "all_pass": ("def test_a():\n    pass\n\ndef test_b():\n    pass\n", 0),
    "one_skipped": ("import pytest\n\ndef test_a():\n    pass\n\n"
                    "def test_b():\n    pytest.skip('no such backend')\n", 125),
    "all_skipped": ("import pytest\n\ndef test_a():\n    pytest.skip('no window')\n", 125),
    "module_skipped": ("import pytest\nnothing = pytest.importorskip('no_such_module_xyz')\n\n"
                       "def test_a():\n    pass\n", 125),
    "skip_and_fail": ("import pytest\n\ndef test_a():\n    pytest.skip('no window')\n\n"
                      "def test_b():\n    assert False, 'broken'\n", 1),
    "fail_printing_skip": ("def test_a():\n    print('SKIP: not really')\n    assert False\n", 1),
    "fixture_error_and_skip": ("import pytest\n\n@pytest.fixture\ndef broken():\n"
                               "    raise RuntimeError('fixture')\n\n"
                               "def test_a(broken):\n    pass\n\n"
                               "def test_b():\n    pytest.skip('x')\n", 1),
    "skip_in_teardown_fails": ("import pytest\n\n@pytest.fixture\ndef bad():\n    yield\n"
                               "    raise RuntimeError('teardown')\n\n"
                               "def test_a(bad):\n    pytest.skip('x')\n", 1),
    "collection_error": ("import no_such_module_xyz\n\ndef test_a():\n    pass\n", 2),
    "no_tests": ("x = 1\n", 5),  # pytest: no tests collected
    "exit_125": ("import sys\n\ndef test_a():\n    sys.exit(125)\n", 1),
    "xfail": ("import pytest\n\n@pytest.mark.xfail(strict=True)\ndef test_a():\n"
              "    assert False\n", 0),
    "xpass_strict": ("import pytest\n\n@pytest.mark.xfail(strict=True)\ndef test_a():\n"
                     "    pass\n", 1),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_runner_verdicts(tmp_path, name):
    source, expected = CASES[name]
    test_file = tmp_path / ("test_%s.py" % name)
    test_file.write_text(textwrap.dedent(source))
    result = subprocess.run([sys.executable, RUNNER, str(test_file)], cwd=str(tmp_path),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            timeout=120)
    assert result.returncode == expected, result.stdout
    if expected == 125:
        assert "SKIP: " in result.stdout and "-> skipped" in result.stdout, result.stdout


def test_every_ctest_test_reports_skips_by_exit_code_only():
    """Every Python test of this build runs through the runner with SKIP_RETURN_CODE 125, and no
    test has SKIP_REGULAR_EXPRESSION (a failing test that printed the word would become a skip)."""
    binary_dir = os.environ.get("HYBRIDVR_BINARY_DIR")
    if not binary_dir:
        pytest.skip("HYBRIDVR_BINARY_DIR not set (run through ctest)")
    listing = subprocess.run(["ctest", "--show-only=json-v1"], cwd=binary_dir,
                             stdout=subprocess.PIPE, text=True, check=True, timeout=120)
    tests = json.loads(listing.stdout)["tests"]
    assert len(tests) > 50
    python_tests = 0
    for test in tests:
        properties = {p["name"]: p["value"] for p in test.get("properties", [])}
        command = test.get("command", [])
        name = test["name"]
        assert "SKIP_REGULAR_EXPRESSION" not in properties, name
        if any("pytest" in part for part in command):
            python_tests += 1
            assert command[1] == RUNNER, (name, command)
            assert properties.get("SKIP_RETURN_CODE") == 125, (name, properties)
    assert python_tests >= 8
