#!/usr/bin/env python3
"""Fails when a document names something that does not exist.

Checked in every tracked Markdown file (README.md, docs/, the READMEs of the
subdirectories; generated reports under docs/reproduction/ too):
  - links [text](target): the file exists, and its #anchor (a heading's
    GitHub slug or an explicit <a id="...">) exists in it;
  - paths written out, `docs/x.md#anchor` and tree paths such as
    `engine/src/world.cpp` or bench/threads.sh: the file or directory exists;
  - "docs/model.md §8.4" and "docs/building.md §3" (also in code comments of
    every tracked source file): that numbered section or item exists; and
    'docs/performance.md, "Threads"': a heading starting with that name;
  - `ratchet SUB ... --flag`: SUB is a subcommand of the ratchet binary and
    every --flag on the line is one of its options (from `ratchet SUB --help`);
  - a shipped scene name after `ratchet run|bench|prepare|snapshot`: a file
    assets/scenes/NAME.json exists; and README.md names every shipped scene.
usage: check_docs.py SOURCE_DIR RATCHET_EXECUTABLE
"""
import os
import re
import subprocess
import sys

SRC, RATCHET = sys.argv[1], sys.argv[2]
errors = []


def err(where, msg):
    errors.append(f"{where}: {msg}")


def tracked():
    out = subprocess.run(["git", "-C", SRC, "ls-files"], capture_output=True, text=True)
    if out.returncode == 0 and out.stdout.strip():
        return out.stdout.split("\n")
    files = []  # not a git checkout (a source tarball): walk the tree
    for root, dirs, names in os.walk(SRC):
        dirs[:] = [d for d in dirs if not d.startswith(".") and not d.startswith("build")]
        files += [os.path.relpath(os.path.join(root, n), SRC) for n in names]
    return files


FILES = [f for f in tracked() if f]
MD = [f for f in FILES if f.endswith(".md")]


def slug(heading):
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to '-'."""
    h = re.sub(r"<[^>]+>", "", heading.strip()).lower()
    h = re.sub(r"[`*_]", "", h)
    h = re.sub(r"[^\w\- ]", "", h, flags=re.UNICODE)
    return h.replace(" ", "-")


anchor_cache = {}


def anchors(path):
    if path not in anchor_cache:
        text = open(os.path.join(SRC, path), encoding="utf-8").read()
        text_nc = re.sub(r"```.*?```", "", text, flags=re.S)
        found, seen = set(), {}
        for m in re.finditer(r"^#{1,6}\s+(.*?)\s*#*\s*$", text_nc, flags=re.M):
            s = slug(m.group(1))
            n = seen.get(s, 0)
            seen[s] = n + 1
            found.add(s if n == 0 else f"{s}-{n}")
        found |= set(re.findall(r'<a\s+(?:id|name)="([^"]+)"', text))
        anchor_cache[path] = found
    return anchor_cache[path]


def sections(path):
    """Numbered sections ("## 8. Measurements", "### 8.4 ...") or, for
    building.md, the numbered items of its list."""
    text = open(os.path.join(SRC, path), encoding="utf-8").read()
    nums = set(re.findall(r"^#{2,4}\s+(\d+(?:\.\d+)*)\.?\s", text, flags=re.M))
    if path.endswith("building.md"):
        nums |= set(re.findall(r"^(\d+)\.\s", text, flags=re.M))
    return nums


def exists(rel):
    return os.path.exists(os.path.join(SRC, rel))


# Placeholders in written-out paths: NNNNNN, DIR, <view>, *, {a,b}, ...
PLACEHOLDER = re.compile(r"N{2,}|[A-Z]{2,}|<|\*|\{|\$|\.\.\.|_k<")
TREE = r"(?:engine|headless|viewer|tests|bench|assets|docs|scripts|fuzz|\.ci)/"
PATH_RE = re.compile(r"(?<![\w/.$-])(" + TREE + r"[\w./#${}*<>-]*[\w/}*>])")
LINK_RE = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
SECTION_RE = re.compile(r"docs/(model|building)\.md,?\s+§\s?(\d+(?:\.\d+)*)((?:\s*[-–,]\s*§?\d+(?:\.\d+)*)*)")
MODEL_SHORT_RE = re.compile(r"\[model §(\d+(?:\.\d+)*)")

for md in MD:
    text = open(os.path.join(SRC, md), encoding="utf-8").read()
    base = os.path.dirname(md)
    for n, line in enumerate(text.split("\n"), 1):
        where = f"{md}:{n}"
        for target in LINK_RE.findall(line):
            if re.match(r"^[a-z]+:", target):
                continue  # http:, https:, mailto:
            path, _, anchor = target.partition("#")
            dest = os.path.normpath(os.path.join(base, path)) if path else md
            if not exists(dest):
                err(where, f"link to a missing file: {target}")
            elif anchor and dest.endswith(".md") and anchor not in anchors(dest):
                err(where, f"link to a missing anchor: {target}")
        for p in PATH_RE.findall(line):
            path, _, anchor = p.partition("#")
            path = path.rstrip(".")
            if PLACEHOLDER.search(path) or path.startswith("docs/reproduction/DIR"):
                continue
            if not exists(path) and not any(exists(path + e) for e in (".cpp", ".sh", ".py")):
                # (a program is named after its source: fuzz/make_checkpoint_seeds)
                err(where, f"names a missing file or directory: {path}")
            elif anchor and path.endswith(".md") and anchor not in anchors(path):
                err(where, f"names a missing anchor: {p}")
        for m in MODEL_SHORT_RE.finditer(line):
            if m.group(1) not in sections("docs/model.md"):
                err(where, f"names a missing section: model §{m.group(1)}")

# "docs/model.md §N" and "docs/building.md §N" everywhere, code comments included.
for f in FILES:
    if not re.search(r"\.(md|h|cpp|py|sh|txt|json|in)$|CMakeLists\.txt$", f) or not exists(f):
        continue
    try:
        text = open(os.path.join(SRC, f), encoding="utf-8").read()
    except UnicodeDecodeError:
        continue
    text = re.sub(r"\n\s*(//|#)\s*", " ", text)  # a reference broken across comment lines
    for m in SECTION_RE.finditer(text):
        doc = f"docs/{m.group(1)}.md"
        nums = [m.group(2)] + re.findall(r"\d+(?:\.\d+)*", m.group(3) or "")
        for num in nums:
            if num not in sections(doc):
                err(f, f"names a missing section: {doc} §{num}")

# 'docs/performance.md, "Threads"': a heading that starts with the quoted name.
NAMED_RE = re.compile(r"docs/([\w/]+\.md),? \"([^\"]+)\"")
headings = {}
for f in FILES:
    if not re.search(r"\.(md|h|cpp|py|sh|in)$|CMakeLists\.txt$", f) or not exists(f):
        continue
    try:
        text = open(os.path.join(SRC, f), encoding="utf-8").read()
    except UnicodeDecodeError:
        continue
    text = re.sub(r"\n\s*(//|#)\s*", " ", text)
    for m in NAMED_RE.finditer(text):
        doc = "docs/" + m.group(1)
        if not exists(doc):
            continue  # reported above when in a document
        if doc not in headings:
            body = re.sub(r"```.*?```", "", open(os.path.join(SRC, doc), encoding="utf-8").read(), flags=re.S)
            headings[doc] = [h.strip().lower() for h in re.findall(r"^#{1,6}\s+(.*)$", body, flags=re.M)]
        name = m.group(2).strip().lower()
        if not any(h.startswith(name) or re.sub(r"^[\d.]+\s+", "", h).startswith(name) for h in headings[doc]):
            err(f, f'names a missing section: {doc}, "{m.group(2)}"')

# The ratchet command line.
def run_help(*args):
    out = subprocess.run([RATCHET, *args, "--help"], capture_output=True, text=True)
    return out.stdout + out.stderr


top = run_help()
subs = set(re.findall(r"^  ([a-z]+)\s{2,}", top.split("Subcommands:")[-1], flags=re.M)) if "Subcommands:" in top else set()
if not subs:
    err(RATCHET, "no subcommands found in --help")
flags = {s: set(re.findall(r"(--[a-z][a-z0-9-]*)", run_help(s))) for s in subs}
scenes = {os.path.basename(f)[:-5] for f in FILES if re.match(r"assets/scenes/[^/]+\.json$", f)}

CMD_RE = re.compile(r"(?:^|[\s`(/])ratchet\s+([a-z]+)\b([^`#|;&]*)")
for md in MD:
    if md.startswith("docs/reproduction/"):
        continue  # reports written by an older binary keep their own commands
    text = open(os.path.join(SRC, md), encoding="utf-8").read()
    for n, line in enumerate(text.split("\n"), 1):
        for m in CMD_RE.finditer(line):
            sub, rest = m.group(1), m.group(2)
            if re.match(r"\s+[\w-]+=", rest):
                continue  # a line of ratchet's output ("ratchet phases repeat=1 ...")
            if sub not in subs:
                # prose such as "ratchet run" is a subcommand; other words after
                # "ratchet" (ratchet the paper's way) are English
                if re.search(r"`[^`]*ratchet\s+" + sub, line) or line.lstrip().startswith(("ratchet ", "./build")):
                    err(f"{md}:{n}", f"`ratchet {sub}` is not a subcommand ({', '.join(sorted(subs))})")
                continue
            for fl in re.findall(r"(?<![\w-])(--[a-z][a-z0-9-]*)", rest):
                if fl not in flags[sub]:
                    err(f"{md}:{n}", f"`ratchet {sub}` has no option {fl}")
            if sub in ("run", "bench", "prepare", "snapshot"):
                w = re.match(r"\s*([A-Za-z_][\w-]*)\b(?![./])", rest)
                if w and w.group(1).islower() and w.group(1) not in scenes:
                    err(f"{md}:{n}", f"`ratchet {sub} {w.group(1)}`: no shipped scene {w.group(1)}")

readme = open(os.path.join(SRC, "README.md"), encoding="utf-8").read()
for s in sorted(scenes):
    if f"`{s}`" not in readme:
        err("README.md", f"does not name the shipped scene `{s}`")

for e in errors:
    print(e)
print(f"{len(errors)} problem(s) in {len(MD)} documents")
sys.exit(1 if errors else 0)
