#!/usr/bin/python3
"""Every relative link and image of README.md and docs/**/*.md resolves (a file, and a
heading for a #fragment, slugged as GitHub does), and every backticked repository path
(`docs/...`, `deploy/...`, `tests/...`, `tools/...` ending in a file type) exists.

Usage: check_links.py SOURCE_DIR. Prints each problem; exit 1 when there is one.
"""
import os, re, sys
if len(sys.argv) != 2:
    print(__doc__, file=sys.stderr)
    sys.exit(2)
root = sys.argv[1]
def slug(h):
    h = h.strip().lower()
    h = re.sub(r'[^\w\- ]', '', h)
    return h.replace(' ', '-')
files = [os.path.join(root, 'README.md')]
for d, _, fs in os.walk(os.path.join(root, 'docs')):
    files += [os.path.join(d, f) for f in fs if f.endswith('.md')]
anchors = {}
for f in files:
    seen = {}
    out = set()
    for line in open(f):
        m = re.match(r'^(#+)\s+(.*)$', line)
        if m:
            s = slug(m.group(2)); n = seen.get(s, 0); seen[s] = n + 1
            out.add(s if n == 0 else f"{s}-{n}")
    anchors[os.path.abspath(f)] = out
bad = 0
for f in files:
    text = open(f).read()
    text = re.sub(r'```.*?```', '', text, flags=re.S)
    for m in re.finditer(r'!?\[[^\]]*\]\(([^)\s]+)\)', text):
        target = m.group(1)
        if re.match(r'^[a-z]+:', target): continue
        path, _, frag = target.partition('#')
        full = os.path.abspath(os.path.join(os.path.dirname(f), path)) if path else os.path.abspath(f)
        if not os.path.exists(full):
            print(f"{f}: missing {target}"); bad += 1; continue
        if frag and full.endswith('.md') and frag not in anchors.get(full, set()):
            print(f"{f}: no anchor #{frag} in {path or 'itself'}"); bad += 1
    # backticked doc and figure paths
    for m in re.finditer(r'`((?:docs|deploy|tests|tools)/[A-Za-z0-9_./-]+\.(?:md|png|yaml|xml|cpp|hpp|py))`', text):
        p = m.group(1)
        if '<' in p or '*' in p: continue
        if not os.path.exists(os.path.join(root, p)):
            print(f"{f}: no such path `{p}`"); bad += 1
print(f"{len(files)} files, {bad} problems")
sys.exit(1 if bad else 0)
