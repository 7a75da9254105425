#!/usr/bin/env python3
"""The project's text cites its own docs only: every `docs/NAME.md, "Heading"` anywhere in the
tree names a heading of that file, and nothing cites the design inputs that live outside the
repository (DESIGN.md, instruments.md, gui.md, a bare calibration.md, "§" section numbers).
Comment continuations are joined first, so a citation may wrap across comment lines; a list
`"A" and "B"` or `"A", "B"` after one file name checks every heading in it.
Usage: check_doc_citations.py [SOURCE_DIR] [-v]"""
import os, re, sys

args = [a for a in sys.argv[1:] if a != '-v']
verbose = '-v' in sys.argv
root = args[0] if args else os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
skip_dirs = {'.git', 'build', 'node_modules'}
external = re.compile(r'DESIGN\.md|(?<![/\w])(?:instruments|gui|calibration)\.md|§')

def headings(path):
    out, fence = set(), False
    for line in open(path, encoding='utf-8'):
        if line.lstrip().startswith('```'):
            fence = not fence
            continue
        if not fence and re.match(r'#{1,6} ', line):
            out.add(line.lstrip('#').strip())
    return out

docs = {f: headings(os.path.join(root, 'docs', f)) for f in os.listdir(os.path.join(root, 'docs')) if f.endswith('.md')}
# Join a newline and the next line's comment marker (//, #, *, """-less text) into one space.
join = re.compile(r'\s*\n\s*(?://+|#+|\*+)?\s*')
cite = re.compile(r'(?:docs/([\w.-]+\.md)`?|\]\(([\w.-]+\.md)\)),\s*((?:"[^"\n]+"(?:\s*(?:,|and)\s*(?="))?)+)')
quoted = re.compile(r'"([^"]+)"')
bad = checked = 0
for dirpath, dirnames, filenames in os.walk(root):
    dirnames[:] = [d for d in dirnames if d not in skip_dirs]
    for fn in filenames:
        p = os.path.join(dirpath, fn)
        if os.path.abspath(p) == os.path.abspath(__file__):
            continue
        try:
            text = open(p, encoding='utf-8').read()
        except (UnicodeDecodeError, OSError):
            continue
        if not p.startswith(os.path.join(root, 'docs') + os.sep):
            for n, line in enumerate(text.splitlines(), 1):
                if external.search(line):
                    print(f'{os.path.relpath(p, root)}:{n}: cites a design input outside the repository: {line.strip()[:100]}')
                    bad += 1
        flat = join.sub(' ', text)
        for m in cite.finditer(flat):
            doc = m.group(1) or m.group(2)
            if m.group(2) and not p.startswith(os.path.join(root, 'docs') + os.sep):
                continue  # a relative link outside docs/ names some other file
            if verbose: print(f'{os.path.relpath(p, root)}: docs/{doc} {quoted.findall(m.group(3))}')
            for h in quoted.findall(m.group(3)):
                checked += 1
                if doc not in docs:
                    print(f'{os.path.relpath(p, root)}: cites docs/{doc}, which does not exist'); bad += 1
                elif h not in docs[doc]:
                    print(f'{os.path.relpath(p, root)}: docs/{doc} has no heading "{h}"'); bad += 1
print(f'# {checked} citations checked, {bad} bad', file=sys.stderr)
sys.exit(1 if bad else 0)
