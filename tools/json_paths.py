#!/usr/bin/env python3
"""Print the key paths of a JSON document, one `path type` per line, sorted.

Array elements are `[]`; numbers and null (a non-finite number) are both
`number`, as the documents write non-finite numbers as null. Used to make
crates/liftprop-cli/tests/data/schema/*.paths from the documents the CLI
printed before the documents moved into the library (liftprop::schema).

    liftprop harmonic --json | tools/json_paths.py > harmonic.paths
"""
import json
import sys


def kind(v):
    if isinstance(v, bool):
        return "bool"
    if v is None or isinstance(v, (int, float)):
        return "number"
    if isinstance(v, str):
        return "string"
    if isinstance(v, list):
        return "array"
    return "object"


def walk(v, path, out):
    out.add(f"{path or '.'} {kind(v)}")
    if isinstance(v, dict):
        for k, x in v.items():
            walk(x, f"{path}.{k}", out)
    elif isinstance(v, list):
        for x in v:
            walk(x, f"{path}[]", out)


def main():
    out = set()
    walk(json.load(sys.stdin), "", out)
    # A path seen both as number (null) and as something else keeps both.
    print("\n".join(sorted(out)))


if __name__ == "__main__":
    main()
