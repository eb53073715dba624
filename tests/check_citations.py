#!/usr/bin/env python3
"""Every citation of a document in the sources must resolve.

    tests/check_citations.py [ROOT]          check the repository at ROOT
    tests/check_citations.py --self-test     check the checker on a made-up tree

Scans every source and documentation file of ROOT (the files git knows,
tracked or new and not ignored, or a directory walk without git):
*.cc *.h *.py *.sh *.prm *.md *.txt, CMakeLists.txt and scripts with a #!
line. It looks for

- paths of Markdown files (doc/design.md, cases/README.md, README-fem.md,
  ...), resolved against the citing file's directory, then ROOT: the file
  must exist;
- section numbers after such a path: "doc/design.md §2.2", "§2.7–2.8"
  (every section of the range), "§1 and §4", "§2.2, §2.7"; after a path in
  doc/ the "§" may be left out ("doc/design.md 2.3"), and the number may
  continue on the next line of a comment. The document must have a heading
  with that number ("## 2. ...", "### 2.8 ...");
- citations of documents kept outside the repository: the old design notes'
  file name in capitals, "reference/...md" (or "reference §N") and
  "../shared". They are errors wherever they appear.

Each problem is printed as FILE:LINE: CITATION: what is missing, and the
exit status is 1. The self-test runs first in every mode (and alone with
--self-test): a tree with good and bad citations must give exactly the bad
ones, so the check cannot pass silently. Python 3 standard library only.
"""

import os
import re
import subprocess
import sys
import tempfile

EXTENSIONS = (".cc", ".h", ".py", ".sh", ".prm", ".md", ".txt")
NAMES = ("CMakeLists.txt",)
SKIPPED_DIRECTORIES = {".git", "__pycache__", "results"}

NUMBER = r"\d+(?:\.\d+)*"
# A Markdown path: starts at a word boundary (not inside a longer path or a
# URL), may begin with ./ or ../ segments.
MARKDOWN_PATH = re.compile(r"(?<![\w./\-])((?:\.\.?/)*\w[\w./\-]*\.md)(?![\w\-])")
# What may follow a path: an optional closing quote, then the first number.
FIRST_SECTION = re.compile(r"[`'\"]?[ \t]*(§[ \t]*)?(" + NUMBER + r")(?![\w.]*\w)")
RANGE_END = re.compile(r"[ \t]*[–\-][ \t]*§?[ \t]*(" + NUMBER + r")(?![\w.]*\w)")
NEXT_SECTION = re.compile(r"[ \t]*(?:,|;|and|or|&)[ \t]*§[ \t]*(" + NUMBER + r")(?![\w.]*\w)")
COMMENT_LEADER = re.compile(r"^[ \t]*(?:/\*+|\*+|//+|#+|--|;+)?[ \t]*")
HEADING = re.compile(r"^#{1,6}[ \t]+(" + NUMBER + r")\.?(?:[ \t]|$)")
# Documents outside the repository (spelled so that this file does not
# match itself).
FORBIDDEN = [
    (re.compile(r"(?<![\w/])" + "DESIGN" + r"\.md"),
     "cites the design notes outside the repository; cite doc/design.md"),
    (re.compile(r"(?<![\w\-])reference/[\w.\-]+\.md"),
     "cites a reference note outside the repository; cite doc/design.md "
     "or doc/verification.md"),
    (re.compile(r"(?<![\w/\-])" + "reference" + r" §"),
     "cites a reference note outside the repository by its short name; cite "
     "doc/design.md or doc/verification.md"),
    (re.compile(r"\.\./" + "shared" + r"\b"),
     "points outside the repository"),
]


def is_candidate(path):
    name = os.path.basename(path)
    if name in NAMES or name.endswith(EXTENSIONS):
        return True
    if "." in name:
        return False
    try:
        with open(path, "rb") as f:
            return f.read(2) == b"#!"
    except OSError:
        return False


def list_files(root):
    """Relative paths of the files to scan."""
    root = os.path.realpath(root)
    names = None
    try:
        top = subprocess.run(["git", "-C", root, "rev-parse", "--show-toplevel"],
                             capture_output=True, text=True, check=True).stdout.strip()
        if os.path.realpath(top) == root:
            listing = subprocess.run(
                ["git", "-C", root, "ls-files", "-z", "--cached", "--others",
                 "--exclude-standard"],
                capture_output=True, text=True, check=True).stdout
            names = sorted(set(n for n in listing.split("\0") if n))
    except (OSError, subprocess.CalledProcessError):
        names = None
    if names is None:
        names = []
        for directory, subdirectories, files in os.walk(root):
            subdirectories[:] = sorted(
                d for d in subdirectories
                if d not in SKIPPED_DIRECTORIES and not d.startswith("build"))
            for f in sorted(files):
                names.append(os.path.relpath(os.path.join(directory, f), root))
    me = os.path.realpath(__file__)
    result = []
    for name in names:
        full = os.path.join(root, name)
        if os.path.isfile(full) and os.path.realpath(full) != me and is_candidate(full):
            result.append(name)
    return result


def headings(path, cache):
    """The section numbers of a Markdown file's headings (outside code)."""
    if path not in cache:
        numbers = set()
        fenced = False
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                if line.lstrip().startswith("```"):
                    fenced = not fenced
                    continue
                m = None if fenced else HEADING.match(line)
                if m:
                    numbers.add(m.group(1))
        cache[path] = numbers
    return cache[path]


def expand(first, last):
    """The sections of a range first–last: 2.1–2.5 is 2.1, 2.2, …, 2.5."""
    a, b = first.split("."), last.split(".")
    if len(a) == len(b) and a[:-1] == b[:-1] and int(a[-1]) <= int(b[-1]) \
            and int(b[-1]) - int(a[-1]) <= 50:
        return [".".join(a[:-1] + [str(k)]) for k in range(int(a[-1]), int(b[-1]) + 1)]
    return [first, last]


def sections_after(text, bare_allowed):
    """Section numbers cited at the start of text, and how much was read."""
    m = FIRST_SECTION.match(text)
    if not m or (m.group(1) is None and not bare_allowed):
        return [], 0
    found = [m.group(2)]
    position = m.end()
    while True:
        r = RANGE_END.match(text, position)
        if r:
            found[-1:] = expand(found[-1], r.group(1))
            position = r.end()
            continue
        n = NEXT_SECTION.match(text, position)
        if n:
            found.append(n.group(1))
            position = n.end()
            continue
        return found, position


def resolve(root, citing, path):
    """The file a cited path names, or None."""
    cleaned = path
    while cleaned.startswith("./"):
        cleaned = cleaned[2:]
    for base in (os.path.dirname(os.path.join(root, citing)), root):
        candidate = os.path.normpath(os.path.join(base, cleaned))
        if os.path.isfile(candidate):
            return candidate
    return None


def check(root, files=None):
    """Problems (file, line, citation, message) in the files of root."""
    root = os.path.realpath(root)
    if files is None:
        files = list_files(root)
    problems = []
    cache = {}
    count = 0
    for name in files:
        with open(os.path.join(root, name), encoding="utf-8", errors="replace") as f:
            lines = f.read().split("\n")
        for index, line in enumerate(lines):
            forbidden_spans = []
            for pattern, message in FORBIDDEN:
                for m in pattern.finditer(line):
                    problems.append((name, index + 1, m.group(0), message))
                    forbidden_spans.append((m.start(), m.end()))
            for m in MARKDOWN_PATH.finditer(line):
                if any(a < m.end() and m.start() < b for a, b in forbidden_spans):
                    continue
                count += 1
                path = m.group(1)
                tail = line[m.end():]
                in_doc = path.startswith("doc/") or path.startswith("./doc/")
                sections, used = sections_after(tail, in_doc)
                citation = path + tail[:used]
                if not sections and tail.strip() in ("", "`") and index + 1 < len(lines):
                    # The number may continue on the next line of a comment.
                    following = COMMENT_LEADER.sub("", lines[index + 1], count=1)
                    sections, used = sections_after(following, in_doc)
                    if sections:
                        citation = path + " " + following[:used].strip()
                target = resolve(root, name, path)
                if target is None:
                    problems.append((name, index + 1, citation.strip(),
                                     "no such file: " + path))
                    continue
                if sections and target.endswith(".md"):
                    have = headings(target, cache)
                    missing = [s for s in sections if s not in have]
                    if missing:
                        problems.append((name, index + 1, citation.strip(),
                                         path + " has no section " +
                                         ", ".join(missing)))
    return problems, count, len(files)


def self_test():
    """The checker on a made-up tree: exactly the bad citations fail."""
    files = {
        "README.md": "# Tree\n\nSee `doc/design.md` §2.1 and doc/verification.md §1.\n",
        "doc/design.md": ("# Design\n\n## 1. One\n\n### 1.2 Sub\n\n## 2. Two\n\n"
                          "### 2.1 A\n\n### 2.2 B\n\n### 2.3 C\n\n"
                          "```\n## 9. not a heading\n```\n"),
        "doc/verification.md": "# Verification\n\n## 1. Only\n",
        "src/good.cc": ("// doc/design.md §1.2, §2.1–2.3 and doc/verification.md §1\n"
                        "/* (doc/design.md\n"
                        " * §2.2) and README.md */\n"
                        "const char *doc = \"(doc/design.md 2.1): see doc/design.md\";\n"
                        "# doc/design.md §2 items 5–7; https://example.org/x/NOTES.md\n"),
        "src/bad.cc": ("// doc/design.md §9.9\n"                       # 1: no section
                       "// doc/design.md §2.1–2.5\n"                   # 2: no 2.4, 2.5
                       "// doc/missing.md §1\n"                        # 3: no file
                       "// " + "DESIGN" + ".md §2\n"                   # 4: outside
                       "// reference/contact-and-verification.md §1\n"  # 5: outside
                       "// ../" + "shared/notes\n"                     # 6: outside
                       "// see notes/absent.md\n"                      # 7: no file
                       "// doc/design.md\n"                            # 8: no section 9
                       "//   §9 (the fenced heading does not count)\n"
                       "// doc/design.md §1 and §3\n"                  # 10: no 3
                       "// R = a²b²/w³ (" + "reference" + " §2)\n"),  # 11: outside
        "scripts/run": "#!/bin/sh\n# doc/verification.md §2\n",       # 2: no section
    }
    expected = {("src/bad.cc", k) for k in (1, 2, 3, 4, 5, 6, 7, 8, 10, 11)}
    expected.add(("scripts/run", 2))
    with tempfile.TemporaryDirectory() as tree:
        for name, text in files.items():
            path = os.path.join(tree, name)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
        problems, _, n_files = check(tree)
        found = {(p[0], p[1]) for p in problems}
        wrong = []
        if n_files != len(files):
            wrong.append(f"scanned {n_files} files of {len(files)}")
        for missing in sorted(expected - found):
            wrong.append("a bad citation passed: %s:%d" % missing)
        for extra in sorted(found - expected):
            wrong.append("a good citation failed: %s:%d" % extra)
        for p in problems:
            if p[:2] == ("src/bad.cc", 2) and "2.4, 2.5" not in p[3]:
                wrong.append("the range 2.1–2.5 was not expanded: " + p[3])
        os.remove(os.path.join(tree, "src", "bad.cc"))
        os.remove(os.path.join(tree, "scripts", "run"))
        problems, _, _ = check(tree)
        for p in problems:
            wrong.append("the good tree fails: %s:%d: %s: %s" % p)
    return wrong


def main(arguments):
    if arguments[:1] in (["-h"], ["--help"]):
        print(__doc__)
        return 0
    wrong = self_test()
    if wrong:
        print("check_citations.py: the self-test fails, the check cannot be trusted:")
        for w in wrong:
            print("  " + w)
        return 1
    if arguments == ["--self-test"]:
        print("check_citations.py: self-test passed")
        return 0
    if len(arguments) > 1 or (arguments and arguments[0].startswith("-")):
        print(__doc__)
        return 2
    root = arguments[0] if arguments else os.path.dirname(
        os.path.dirname(os.path.abspath(__file__)))
    if not os.path.isdir(root):
        print("check_citations.py: no such directory: " + root)
        return 2
    problems, count, n_files = check(root)
    for name, line, citation, message in problems:
        print(f"{name}:{line}: {citation}: {message}")
    if problems:
        print(f"{len(problems)} citation problem(s) in {n_files} files")
        return 1
    print(f"{count} document citations in {n_files} files: all resolve")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
