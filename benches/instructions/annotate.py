#!/usr/bin/env python3
"""Instructions per evaluation of each machine instruction of one function, from callgrind.

    valgrind --tool=callgrind --dump-instr=yes --dump-line=no --compress-strings=no \
        --compress-pos=no --callgrind-out-file=OUT --toggle-collect='instructions::run_scalar' \
        benches/instructions/target/release/instructions FILE.fll
    python3 benches/instructions/annotate.py OUT benches/instructions/target/release/instructions \
        'fuzzy_core::plan::Plan::eval_general' ROWS

prints the function's disassembly (objdump) with each executed instruction's count divided
by ROWS (the rows of FILE.fld, which `instructions FILE.fll` prints), and the total: where a
small system's fixed cost per call goes, instruction by instruction.
"""
import collections
import re
import subprocess
import sys


def counts(out, function):
    """Self counts by address of `function` in a callgrind file written with the options above."""
    by_address = collections.Counter()
    current = ''
    after_call = False
    with open(out) as lines:
        for line in lines:
            if line.startswith('fn='):
                current = line[3:].strip()
                continue
            if line.startswith('calls='):
                # The next position line is the call's inclusive cost, not the function's own.
                after_call = True
                continue
            fields = line.split()
            if len(fields) == 2 and fields[0].startswith('0x'):
                if after_call:
                    after_call = False
                elif current == function:
                    by_address[int(fields[0], 16)] += int(fields[1])
    return by_address


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    out, binary, function, rows = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
    by_address = counts(out, function)
    if not by_address:
        sys.exit(f'no instructions of {function} in {out}')
    print(f'total {sum(by_address.values()) / rows:.1f} per evaluation')
    start, stop = min(by_address), max(by_address) + 16
    listing = subprocess.run(
        ['objdump', '-d', '--no-show-raw-insn', '-C', f'--start-address={start}',
         f'--stop-address={stop}', binary],
        capture_output=True, text=True, check=True).stdout
    for line in listing.splitlines():
        match = re.match(r'^\s*([0-9a-f]+):\s*(.*)$', line)
        if match and by_address.get(int(match.group(1), 16)):
            print(f'{by_address[int(match.group(1), 16)] / rows:7.1f}  {match.group(2)}')


if __name__ == '__main__':
    main()
