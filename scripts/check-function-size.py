#!/usr/bin/env python3
"""Fails when a function body outside the tests is longer than the limit.

No function outside the tests is longer than 100 lines (docs/CODE.md).
This is a lexical check, fast enough to run on every build: comments, strings and
preprocessor lines are blanked, then every brace block opened at namespace or class
scope whose header has a parameter list is a function body; its length is the
number of line breaks between its opening and its closing brace (what clang-tidy's
readability-function-size counts). Lambdas and local classes count as
part of the function they are in.

Usage: check-function-size.py [--max-lines N] [--list] [PATH ...]
PATHs default to the tracked C++ sources outside tests (git ls-files).
Exit status: 0 all within the limit, 1 some function is longer, 2 usage error.
"""
import argparse
import re
import subprocess
import sys

CONTAINER = re.compile(r"^(?:template\s*<.*>\s*)?(?:\[\[[^\]]*\]\]\s*)*"
                       r"(?:(?:inline\s+)?namespace\b|class\b|struct\b|union\b|enum\b|extern\s*\"C\")",
                       re.S)
SOURCE_EXTENSIONS = (".cpp", ".cc", ".hpp", ".h")
TEST_PARTS = ("tests/", "/test/", "/tests/")


def blank(text):
    """Comments, string and char literals, preprocessor lines -> spaces (newlines kept)."""
    out = []
    i, n = 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if line_start and c == "#":
            # A preprocessor directive, with its continuation lines.
            j = i
            while j < n and text[j] != "\n":
                j = j + 2 if text[j] == "\\" and j + 1 < n else j + 1
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
            continue
        if c == "/" and text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
            continue
        if c == "/" and text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
            continue
        if c == "R" and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if m:
                end = text.find(")" + m.group(1) + '"', i)
                j = n if end < 0 else end + len(m.group(1)) + 2
                out.append('""' + re.sub(r"[^\n]", " ", text[i + 2:j]))
                i = j
                continue
        if c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # digit separator 1'000
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(c + " " * (min(j, n) - i - 1) + (c if j < n else ""))
            i = j + 1
            continue
        out.append(c)
        line_start = c == "\n" or (line_start and c in " \t")
        i += 1
    return "".join(out)


def functions(text):
    """(first line of the header, body lines) of each function body at namespace/class scope."""
    code = blank(text)
    found = []
    stack = []  # True for a container scope (namespace, class), False for anything else
    header_start = 0
    line = 1
    i = 0
    while i < len(code):
        c = code[i]
        if c == "\n":
            line += 1
        if all(stack) and c in ";}":
            header_start = i + 1
        if c == "{":
            at_container_scope = all(stack)
            header = code[header_start:i].strip()
            if not at_container_scope:
                stack.append(False)
            elif CONTAINER.match(header):
                stack.append(True)
                header_start = i + 1
            elif is_function_header(header):
                end, end_line = skip_block(code, i, line)
                found.append((first_line(code, header_start, line, i), end_line - line))
                i, line = end, end_line
                header_start = i + 1
            else:
                stack.append(False)
        elif c == "}" and stack:
            stack.pop()
            if all(stack):
                header_start = i + 1
        i += 1
    return found


AFTER_PARAMETERS = re.compile(r"^(?:\s|const\b|noexcept\b(?:\s*\([^)]*\))?|override\b|final\b|mutable\b|"
                              r"&&?|->.*|:(?!:).*|try\b|requires\b.*)*$", re.S)


def is_function_header(header):
    """A parameter list, then only qualifiers, a trailing return type or a constructor's
    initializer list (not `T name{...}` or `= {...}`)."""
    if ")" not in header or "=" in header.split("(")[0]:
        return False
    return bool(AFTER_PARAMETERS.match(header[header.rindex(")") + 1:]))


def first_line(code, header_start, brace_line, brace_index):
    """The line where a function's header (its first non-blank character) starts."""
    header = code[header_start:brace_index]
    stripped = header.lstrip()
    leading = header[: len(header) - len(stripped)]
    return brace_line - header.count("\n") + leading.count("\n")


def skip_block(code, i, line):
    """From the '{' at i to its matching '}': (index of that '}', its line)."""
    depth = 0
    while i < len(code):
        c = code[i]
        if c == "\n":
            line += 1
        elif c == "{":
            depth += 1
        elif c == "}":
            depth -= 1
            if depth == 0:
                return i, line
        i += 1
    return i, line


def tracked_sources():
    names = subprocess.run(["git", "ls-files"], check=True, capture_output=True, text=True).stdout.split()
    return [p for p in names if p.endswith(SOURCE_EXTENSIONS) and not any(t in "/" + p for t in TEST_PARTS)
            and "/third_party/" not in p]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--max-lines", type=int, default=100)
    parser.add_argument("--list", action="store_true", help="print every function's length, longest first")
    parser.add_argument("paths", nargs="*")
    args = parser.parse_args()
    paths = args.paths or tracked_sources()
    rows = []
    for path in paths:
        try:
            with open(path, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            print(f"check-function-size: {path}: {e.strerror}", file=sys.stderr)
            return 2
        rows += [(lines, path, start) for start, lines in functions(text)]
    rows.sort(reverse=True)
    if args.list:
        for lines, path, start in rows:
            print(f"{lines:5d}  {path}:{start}")
        return 0
    long = [r for r in rows if r[0] > args.max_lines]
    for lines, path, start in long:
        print(f"{path}:{start}: function body of {lines} lines (limit {args.max_lines})")
    if long:
        print(f"check-function-size: {len(long)} function(s) over {args.max_lines} lines; split them "
              "(declarative tables may be data files)", file=sys.stderr)
        return 1
    print(f"check-function-size: {len(rows)} functions in {len(paths)} files, all within {args.max_lines} lines")
    return 0


if __name__ == "__main__":
    sys.exit(main())
