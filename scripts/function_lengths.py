#!/usr/bin/env python3
# Usage: python3 scripts/function_lengths.py solver/src workbench/src viz/src   (TOP=N rows)
# Lines of every function body in C++ files: a '{' closing a signature (a ')' before it,
# optionally const/override/noexcept or a constructor's initialiser list), not a control
# statement, lambda or aggregate; counted from the signature's first line to the matching '}'.
import re, sys, os
KEYWORDS = re.compile(r'^\s*(if|for|while|switch|else|do|namespace|struct|class|enum|union|try|catch)\b')
def strip(text):
    # drop comments and string/char literals, keep newlines
    out = []; i = 0; n = len(text)
    while i < n:
        c = text[i]
        if text.startswith('//', i):
            j = text.find('\n', i); j = n if j < 0 else j; i = j; continue
        if text.startswith('/*', i):
            j = text.find('*/', i); j = n if j < 0 else j + 2
            out.append('\n' * text.count('\n', i, j)); i = j; continue
        if c in '"\'':
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == '\\' else 1
            out.append(c + c); i = j + 1; continue
        out.append(c); i += 1
    return ''.join(out)
results = []
for root in sys.argv[1:]:
    for dirpath, _, files in os.walk(root):
        for f in files:
            if not f.endswith(('.cpp', '.h')): continue
            path = os.path.join(dirpath, f)
            text = strip(open(path, encoding='utf-8', errors='replace').read())
            stack = []  # (is_function, start_line, name)
            line = 1; stmt_start = 0
            for i, c in enumerate(text):
                if c == '\n': line += 1
                elif c == '{':
                    head = text[stmt_start:i]
                    h = ' '.join(head.split())
                    is_fn = False; name = ''
                    if ')' in h and not KEYWORDS.match(h) and not re.search(r'\]\s*\([^()]*\)\s*(mutable\s*)?(->[^{]*)?$', h) \
                       and not h.endswith('=') and not re.search(r'=\s*\[', h) and not any(s[0] for s in stack):
                        m = re.search(r'([~\w:]+)\s*\(', h)
                        if m and m.group(1) not in ('return', 'sizeof'):
                            is_fn = True; name = m.group(1)
                    start = line - head.count('\n') + (len(head) - len(head.lstrip()) and head[:len(head)-len(head.lstrip())].count('\n'))
                    stack.append((is_fn, start, name, path))
                    stmt_start = i + 1
                elif c == '}':
                    if stack:
                        is_fn, start, name, p = stack.pop()
                        if is_fn: results.append((line - start + 1, p, start, name))
                    stmt_start = i + 1
                elif c == ';':
                    stmt_start = i + 1
results.sort(reverse=True)
for r in results[:int(os.environ.get('TOP', '12'))]:
    print('%4d  %s:%d  %s' % r)
