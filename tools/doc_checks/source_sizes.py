#!/usr/bin/env python3
"""Source sizes: no tracked C++ or Python source over 600 lines, no C++ function over 100 lines.

A function's length runs from the first line of its signature (template line included) to its
closing brace. A function whose body is a data table is exempt when the line just before its
signature is the comment `// size: table`. Files under third-party folders, and files that say
they are generated, are not checked.

The function finder is a heuristic, not a parser: comments, string and character literals and
preprocessor lines are blanked first; a top-level `{` (not inside a function, nor inside
parentheses) opens a function when what precedes it ends like a signature (`)`, qualifiers,
a trailing return type, a constructor's initialiser list).

Usage: source_sizes.py SOURCE_DIR    the self-test, then the files git tracks there; exit 1
                                     naming each finding
       source_sizes.py --self-test   only check the checker, on small synthetic sources"""
import pathlib
import re
import subprocess
import sys
import tempfile

MAX_FILE_LINES = 600
MAX_FUNCTION_LINES = 100
TABLE_MARKER = "// size: table"
CPP_SUFFIXES = (".cpp", ".hpp", ".cc", ".hh", ".cxx", ".h")
THIRD_PARTY_DIRS = ("third_party/", "third-party/", "external/", "vendor/")
GENERATED_MARKERS = ("@generated", "DO NOT EDIT")

IDENT = re.compile(r"[A-Za-z0-9_]")


def blank(text):
    """The text with every character but newlines replaced by a space."""
    return re.sub(r"[^\n]", " ", text)


def strip_cpp(src):
    """src with comments, string/character literals and preprocessor lines blanked (newlines and
    columns kept), so that only code braces and parentheses remain."""
    out = []
    i, n = 0, len(src)
    line_start = True  # only whitespace since the last newline
    while i < n:
        c = src[i]
        if line_start and c == "#":
            j = i
            while True:  # a directive with its continuation lines
                j = src.find("\n", j)
                if j < 0:
                    j = n
                    break
                if src[j - 1] != "\\":
                    break
                j += 1
            out.append(blank(src[i:j]))
            i = j
            continue
        if c == "\n":
            line_start = True
        elif not c.isspace():
            line_start = False
        if src.startswith("//", i):
            j = src.find("\n", i)
            j = n if j < 0 else j
            out.append(blank(src[i:j]))
            i = j
        elif src.startswith("/*", i):
            j = src.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(blank(src[i:j]))
            i = j
        elif c == "R" and src.startswith('R"', i) and raw_prefix_ok(src, i):
            m = re.match(r'R"([^()\\\s]{0,16})\(', src[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            close = ")" + m.group(1) + '"'
            j = src.find(close, i + m.end())
            j = n if j < 0 else j + len(close)
            out.append(blank(src[i:j]))
            i = j
        elif c == '"' or (c == "'" and not digit_separator(src, i)):
            j = i + 1
            while j < n and src[j] != c and src[j] != "\n":
                j += 2 if src[j] == "\\" else 1
            out.append(blank(src[i : j + 1]))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def raw_prefix_ok(src, i):
    """R" at i starts a raw string: R alone, or after the encoding prefixes u8, u, U, L."""
    k = i
    while k > 0 and IDENT.match(src[k - 1]):
        k -= 1
    return src[k:i] in ("", "u8", "u", "U", "L")


def digit_separator(src, i):
    """The ' at i separates digits (1'000'000): its token starts with a digit."""
    k = i
    while k > 0 and (IDENT.match(src[k - 1]) or src[k - 1] in "'."):
        k -= 1
    return k < i and src[k].isdigit()


# The end of a function's signature: `)` with qualifiers, a trailing return type or a
# requires-clause, or a constructor's initialiser list.
SIGNATURE_END = re.compile(
    r"\)\s*(?:const|volatile|noexcept(?:\s*\([^()]*\))?|override|final|mutable|&&|&|\s)*"
    r"(?:->[^;{}]*|requires\b.*|:.*)?$",
    re.S,
)
ACCESS_LABEL = re.compile(r"\b(?:public|protected|private)\s*:(?!:)")


def is_signature(head):
    """What precedes a top-level brace ends like a function's signature (so not a namespace,
    class, enum, extern block or initialiser: those do not end in a parameter list)."""
    return SIGNATURE_END.search(" ".join(head.split())) is not None


def functions(src):
    """(first line, last line, signature) of each top-level C++ function in src."""
    code = strip_cpp(src)
    found = []
    stack = []  # one kind per open brace: scope, func, block, init, expr
    parens = 0
    head_start = 0
    line = 1
    for i, c in enumerate(code):
        if c == "\n":
            line += 1
        elif c == "(":
            parens += 1
        elif c == ")":
            parens = max(0, parens - 1)
        elif c == ";" and parens == 0:
            head_start = i + 1
        elif c == ":" and parens == 0 and ACCESS_LABEL.search(code[head_start : i + 1]):
            head_start = i + 1
        elif c == "{":
            head = code[head_start:i]
            in_function = any(kind == "func" for kind, _, _ in stack)
            if parens > 0:
                kind = "expr"  # a lambda or braced value inside an argument list
            elif in_function:
                kind = "block"
            elif initialiser_brace(head):
                kind = "init"  # a member's braced initialiser in a constructor's list
            elif is_signature(head):
                kind = "func"
            else:
                kind = "scope"
            signature = head.lstrip()
            first = line - signature.count("\n")  # the line the signature starts on
            stack.append((kind, first, " ".join(signature.split())))
            if kind not in ("expr", "init"):
                head_start = i + 1
        elif c == "}":
            if stack:
                kind, first, head = stack.pop()
                if kind == "func":
                    found.append((first, line, head))
                if kind in ("expr", "init"):
                    continue
            head_start = i + 1
    return found


def initialiser_brace(head):
    """head is a constructor's signature and initialiser list so far, and this brace follows a
    member's name: `X() : a_{`, `X() : a_(1), b_{`."""
    h = " ".join(head.split())
    return bool(re.search(r"\)\s*(?:noexcept\s*)?:\s*[^;]*[\w>]\s*$", h)) and not h.endswith(")")


def check_cpp(path, src, findings):
    lines = src.split("\n")
    for first, last, head in functions(src):
        length = last - first + 1
        if length <= MAX_FUNCTION_LINES:
            continue
        if first >= 2 and lines[first - 2].strip() == TABLE_MARKER:
            continue
        findings.append(
            f"{path}:{first}: function of {length} lines (limit {MAX_FUNCTION_LINES}; a data "
            f"table may carry '{TABLE_MARKER}' on the line before): {head[-80:]}"
        )


def is_python(path, src):
    if path.endswith(".py"):
        return True
    return "." not in pathlib.PurePath(path).name and re.match(r"#!.*\bpython", src) is not None


def check_file(path, src, findings):
    """Appends to findings what is wrong with one file (path as it is to be reported)."""
    cpp = path.endswith(CPP_SUFFIXES)
    if not cpp and not is_python(path, src):
        return
    if path.startswith(THIRD_PARTY_DIRS) or any(m in src[:400] for m in GENERATED_MARKERS):
        return
    n = src.count("\n") + (0 if src.endswith("\n") or not src else 1)
    if n > MAX_FILE_LINES:
        findings.append(f"{path}:1: file of {n} lines (limit {MAX_FILE_LINES}): split it")
    if cpp:
        check_cpp(path, src, findings)


def check_tree(root):
    files = subprocess.run(
        ["git", "-C", str(root), "ls-files", "-z"], check=True, capture_output=True, text=True
    ).stdout.split("\0")
    findings = []
    checked = 0
    for path in filter(None, files):
        p = root / path
        if not p.is_file() or p.is_symlink():
            continue
        try:
            src = p.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
        check_file(path, src, findings)
        checked += path.endswith(CPP_SUFFIXES) or is_python(path, src)
    return checked, findings


# ---- self-test ----


def lines_of(n, indent="  "):
    return "".join(f"{indent}x += {k};\n" for k in range(n))


def sized(total):
    """A function with a one-line signature, of `total` lines in all."""
    return f"int f(int x) {{\n{lines_of(total - 2)}}}\n"


def findings_of(path, src):
    out = []
    check_file(path, src, out)
    return out


def self_test():
    failures = []

    def expect(what, path, src, count, starts=None):
        found = findings_of(path, src)
        if len(found) != count or (starts and not found[0].startswith(starts)):
            failures.append(f"{what}: expected {count} finding(s), got {found}")

    limit = MAX_FUNCTION_LINES
    ok, too_long = sized(limit), sized(limit + 1)
    expect("a 100-line function passes", "a.cpp", ok, 0)
    expect("a 101-line function fails", "a.cpp", too_long, 1, "a.cpp:1: function of 101 lines")
    expect("the finding names file:line", "x/b.hpp", "\n\n" + too_long, 1, "x/b.hpp:3:")
    expect("the table marker exempts", "a.cpp", f"{TABLE_MARKER}\n{too_long}", 0)
    expect("the marker only on the line before", "a.cpp", f"{TABLE_MARKER}\n\n{too_long}", 1)

    # Braces in strings, characters, comments and preprocessor lines neither open nor close.
    noise = (
        '  const char* s = "}}}{";\n  char c = \'}\';\n  // }\n  /* } */\n'
        '  auto r = R"x(})x";\n#define CLOSE }\n  long n = 1\'000\'000;\n  char d = \'{\';\n'
        "  long m = 1'000; {\n  m += 1; }\n"
    )
    body = lines_of(limit - 2 - noise.count("\n"))
    noisy = f"int f(int x) {{\n{noise}{body}}}\nint g() {{ return 0; }}\n"
    expect("braces in strings/comments ignored (100)", "a.cpp", noisy, 0)
    noisy = f"int f(int x) {{\n{noise}{body}  x += 1;\n}}\n"
    expect("braces in strings/comments ignored (101)", "a.cpp", noisy, 1, "a.cpp:1: function of 1")

    # The signature's first line counts: a template line and a wrapped parameter list.
    wrapped = f"template <class T>\nint f(T x,\n      int y) {{\n{lines_of(limit - 4)}}}\n"
    expect("a 100-line template function passes", "a.hpp", wrapped, 0)
    expect("a 101-line template function fails", "a.hpp", wrapped.replace("{\n", "{\n\n", 1), 1)

    # Members in a class in a namespace are found; what is in a function belongs to it.
    member = sized(limit + 1).replace("int f(int x) {", "  int f(int x) const noexcept {")
    in_class = f"namespace n {{\nclass C {{\n public:\n{member}}};\n}}  // namespace n\n"
    expect("a member function", "a.hpp", in_class, 1, "a.hpp:4: function of 101")
    expect("a data initialiser", "a.cpp", "const int kTable[] = {\n" + "  1,\n" * 200 + "};\n", 0)
    ctor = f"S::S(int a)\n    : a_{{a}},\n      b_(a) {{\n{lines_of(limit - 3)}}}\n"
    expect("a constructor with braced member initialisers", "a.cpp", ctor, 1, "a.cpp:1:")
    lam = "void f() {\n  run([] {\n" + "    x();\n" * 200 + "  });\n}\n"
    expect("a lambda belongs to its function", "a.cpp", lam, 1, "a.cpp:1:")
    block = "void f() {\n  if (x) {\n" + "    x();\n" * 200 + "  }\n}\n"
    expect("a block belongs to its function", "a.cpp", block, 1, "a.cpp:1:")
    lam = "const auto f = [](int x) {\n" + "  x();\n" * 99 + "};\n"
    expect("a lambda at namespace scope is measured", "a.cpp", lam, 1, "a.cpp:1: function of 101")
    scoped = "namespace n {\nstruct S {\n" + "  int x;\n" * 200 + "};\n}  // namespace n\n"
    expect("a struct or namespace is no function", "a.hpp", scoped, 0)
    scoped = 'extern "C" {\n' + "int f(int x);\n" * 200 + "}\n"
    expect("an extern block is no function", "a.hpp", scoped, 0)
    default_arg = f"int f(int x,\n      S s = {{}}) {{\n{lines_of(limit - 2)}}}\n"
    expect("a braced default argument", "a.cpp", default_arg, 1, "a.cpp:1: function of 101")
    op = "bool operator==(const A& a, const A& b) {\n" + "  x();\n" * 100 + "}\n"
    expect("an operator== is a function", "a.cpp", op, 1)

    # File lengths, for C++ and Python (an extensionless script by its shebang).
    expect("a 600-line file passes", "a.py", "x = 1\n" * MAX_FILE_LINES, 0)
    expect("a 601-line Python file fails", "a.py", "x = 1\n" * 601, 1, "a.py:1: file of 601")
    expect("a 601-line script fails", "tools/s", "#!/usr/bin/env python3\n" + "x = 1\n" * 600, 1)
    expect("a 601-line C++ file fails", "a.cpp", "int x;\n" * 601, 1)
    expect("other files are not checked", "a.md", "x\n" * 1000, 0)
    expect("third-party files are not checked", "third_party/a.cpp", too_long, 0)

    # The tree check: git's files, one with a long function, one fine.
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        (root / "long.cpp").write_text("\n" + too_long)
        (root / "fine.cpp").write_text(ok)
        (root / "untracked.cpp").write_text(too_long)
        subprocess.run(["git", "init", "-q", str(root)], check=True)
        subprocess.run(["git", "-C", str(root), "add", "long.cpp", "fine.cpp"], check=True)
        checked, found = check_tree(root)
        if checked != 2 or len(found) != 1 or not found[0].startswith("long.cpp:2:"):
            failures.append(f"the tree check: {checked} files checked, findings {found}")

    for f in failures:
        print(f"source_sizes self-test FAILED: {f}")
    if not failures:
        print("source_sizes self-test: ok")
    return 1 if failures else 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    if self_test() != 0:
        return 1
    checked, findings = check_tree(pathlib.Path(argv[1]))
    for f in findings:
        print(f)
    if findings:
        print(
            f"\n{len(findings)} finding(s): split the file or function (docs/ARCHITECTURE.md, "
            "'Sizes')"
        )
        return 1
    print(f"source sizes: {checked} files, none over {MAX_FILE_LINES} lines, no function over "
          f"{MAX_FUNCTION_LINES}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
