#!/usr/bin/python3
"""Instructions by stage from a callgrind profile (scripts/count_instructions.sh).

  stages.py PROFILE BINARY UNITS LABEL=NAME[,NAME...] ...

PROFILE was written with --dump-instr=yes. Each executed instruction of BINARY
is resolved with `addr2line -i` to its chain of inlined functions, and counted
for the first LABEL (in argument order) one of whose NAMEs is a substring of a
function in that chain; the rest is "other". Prints instructions per unit
(UNITS: the body-steps, evaluations or lookups the profile covers) by label.
"""
import collections
import os
import re
import subprocess
import sys


def instruction_costs(path, binary):
    """Self cost per instruction address of the object `binary`."""
    names, costs = {}, collections.Counter()
    in_obj, addr, after_call, npos = False, 0, False, 1
    want = os.path.realpath(binary)
    for line in open(path):
        if line.startswith('positions:'):
            npos = len(line.split()) - 1  # instr, and line where --dump-line=yes (the default)
            continue
        m = re.match(r'(c?ob)=\((\d+)\)(?: (.*))?', line)
        if m:
            if m.group(3):
                names[m.group(2)] = m.group(3).strip()
            if m.group(1) == 'ob':
                in_obj = os.path.realpath(names.get(m.group(2), '')) == want
            continue
        if line.startswith('calls='):
            after_call = True  # the next cost line is the callee's inclusive cost
            continue
        if not line[:1] or line[0] not in '+-*0123456789':
            continue
        tok = line.split()
        p = tok[0]
        if p[0] in '+-':
            step = int(p[1:], 0)
            addr += step if p[0] == '+' else -step
        elif p != '*':
            addr = int(p, 0)
        if after_call:
            after_call = False
            continue
        if in_obj and len(tok) > npos:
            costs[addr] += int(tok[npos])
    return costs


def inline_chains(binary, addrs):
    out = subprocess.run(['addr2line', '-a', '-i', '-f', '-C', '-e', binary] + [hex(a) for a in addrs],
                         capture_output=True, text=True, check=True).stdout.splitlines()
    chains, cur, i = {}, None, 0
    while i < len(out):
        if out[i].startswith('0x'):
            cur = int(out[i], 16)
            chains[cur] = []
            i += 1
        else:
            chains[cur].append(out[i])  # the function; the next line is its file:line
            i += 2
    return chains


def main():
    path, binary, units = sys.argv[1], sys.argv[2], float(sys.argv[3])
    labels = [(a.split('=', 1)[0], a.split('=', 1)[1].split(',')) for a in sys.argv[4:]]
    costs = instruction_costs(path, binary)
    chains = inline_chains(binary, sorted(costs))
    by_label = collections.Counter()
    for a, c in costs.items():
        chain = chains.get(a, [])
        label = next((l for l, keys in labels if any(k in f for k in keys for f in chain)), 'other')
        by_label[label] += c
    total = sum(by_label.values())
    for label, _ in labels + [('other', [])]:
        print(f'  {label:<28} {by_label[label] / units:9.1f}  {100.0 * by_label[label] / total:5.1f} %')
    print(f'  {"total":<28} {total / units:9.1f}')


if __name__ == '__main__':
    main()
