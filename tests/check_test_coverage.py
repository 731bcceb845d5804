#!/usr/bin/env python3
"""Checks that ctest runs every test case, and that every ctest test runs one.

A Catch2 executable's test cases are what `<exe> --list-test-names-only` prints; the cases a
ctest test runs are what the same executable prints for that test's own arguments (its test
spec) with `--list-test-names-only` added, so Catch2 itself decides what each spec matches.
Fails, naming them, on:
  - a test case that no ctest test runs (an orphan),
  - a ctest test of a Catch2 executable that matches no test case,
  - a Catch2 executable that is missing (not built) or cannot list its tests.
With --pytest-root, the same for pytest: every test that `pytest --collect-only` finds under
that directory must be collected by some ctest test that runs pytest, and each such ctest
test must collect at least one.

Usage: check_test_coverage.py --ctest CTEST --build-dir DIR --catch-executables FILE
                              [--pytest-root DIR --source-dir DIR]
"""
import argparse
import json
import os
import subprocess
import sys


def ctest_tests(ctest, build_dir):
    out = subprocess.run([ctest, "--test-dir", build_dir, "--show-only=json-v1"],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)["tests"]


def properties(test):
    return {p["name"]: p["value"] for p in test.get("properties", [])}


def environment(test):
    env = dict(os.environ)
    for item in properties(test).get("ENVIRONMENT", []):
        key, _, value = item.partition("=")
        env[key] = value
    return env


def catch_names(command, cwd):
    """The test case names `command --list-test-names-only` prints (Catch2 v2)."""
    run = subprocess.run(command + ["--list-test-names-only"], cwd=cwd,
                         capture_output=True, text=True, timeout=60)
    if run.returncode < 0:
        raise RuntimeError(f"{' '.join(command)} --list-test-names-only died "
                           f"(signal {-run.returncode}): {run.stderr.strip()}")
    return {line for line in run.stdout.splitlines() if line.strip()}


def check_catch(tests, executables, problems):
    by_exe = {os.path.realpath(e): [] for e in executables}
    for t in tests:
        command = t.get("command") or []
        if command and os.path.realpath(command[0]) in by_exe:
            by_exe[os.path.realpath(command[0])].append(t)
    n_cases = 0
    for exe, entries in sorted(by_exe.items()):
        label = os.path.basename(exe)
        if not os.path.isfile(exe):
            problems.append(f"{label}: the Catch2 executable {exe} is not built")
            continue
        cases = catch_names([exe], os.path.dirname(exe))
        if not cases:
            problems.append(f"{label}: the Catch2 executable lists no test case")
        n_cases += len(cases)
        run = set()
        for t in entries:
            cwd = properties(t).get("WORKING_DIRECTORY", os.path.dirname(exe))
            matched = catch_names(t["command"], cwd)
            if not matched:
                problems.append(f"ctest test '{t['name']}' runs no test case of {label} "
                                f"(its arguments: {t['command'][1:]})")
            run |= matched
        for case in sorted(cases - run):
            problems.append(f"{label}: test case '{case}' is run by no ctest test")
    return n_cases


def pytest_ids(command, cwd, env, source_dir):
    """The node ids `command` collects: its verbosity options replaced by one -q, node ids
    relative to source_dir, no cache written."""
    quiet = {"-q", "-qq", "-qqq", "--quiet", "-v", "-vv", "-vvv", "--verbose"}
    command = [a for a in command if a not in quiet]
    command += ["--collect-only", "-q", f"--rootdir={source_dir}", "-p", "no:cacheprovider"]
    run = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True,
                         timeout=240)
    if run.returncode not in (0, 5):
        raise RuntimeError(f"{' '.join(command)} failed ({run.returncode}):\n"
                           f"{run.stdout}{run.stderr}")
    return {line.strip() for line in run.stdout.splitlines() if "::" in line}


def is_pytest(command):
    return "pytest" in command[1:3] or os.path.basename(command[0]) in ("pytest", "py.test")


def check_pytest(tests, pytest_root, source_dir, problems):
    entries = [t for t in tests if t.get("command") and is_pytest(t["command"])]
    if not entries:
        problems.append(f"no ctest test runs pytest, yet {pytest_root} holds the pytest suites")
        return 0
    python = entries[0]["command"][0]
    everything = pytest_ids([python, "-m", "pytest", pytest_root], source_dir,
                            environment(entries[0]), source_dir)
    run = set()
    for t in entries:
        cwd = properties(t).get("WORKING_DIRECTORY", source_dir)
        ids = pytest_ids(t["command"], cwd, environment(t), source_dir)
        if not ids:
            problems.append(f"ctest test '{t['name']}' collects no pytest test")
        run |= ids
    for test_id in sorted(everything - run):
        problems.append(f"pytest test '{test_id}' is run by no ctest test")
    return len(everything)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ctest", required=True)
    parser.add_argument("--build-dir", required=True)
    parser.add_argument("--catch-executables", required=True)
    parser.add_argument("--pytest-root")
    parser.add_argument("--source-dir")
    args = parser.parse_args()

    with open(args.catch_executables, encoding="utf-8") as f:
        executables = [line.strip() for line in f if line.strip()]
    tests = ctest_tests(args.ctest, args.build_dir)
    problems = []
    n_catch = check_catch(tests, executables, problems)
    n_pytest = 0
    if args.pytest_root:
        n_pytest = check_pytest(tests, args.pytest_root, args.source_dir, problems)
    if problems:
        print(f"{len(problems)} problem(s) with the ctest tests:", file=sys.stderr)
        for p in problems:
            print(f"  {p}", file=sys.stderr)
        return 1
    print(f"{len(tests)} ctest tests run all {n_catch} test cases of {len(executables)} "
          f"Catch2 executables and all {n_pytest} pytest tests")
    return 0


if __name__ == "__main__":
    sys.exit(main())
