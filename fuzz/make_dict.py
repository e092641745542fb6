#!/usr/bin/env python3
"""Writes fuzz/config.dict, libFuzzer's dictionary for fuzz_config: every property name
and every string enum/const value of the config schema, as JSON tokens, and the pieces
of an override. Regenerate after a schema change:
    build/bin/alula schema | python3 fuzz/make_dict.py > fuzz/config.dict
"""
import json
import sys

schema = json.load(sys.stdin)
keys, values = set(), set()


def walk(x):
    if isinstance(x, dict):
        for k, v in x.items():
            if k == "properties" and isinstance(v, dict):
                keys.update(v.keys())
            elif k == "enum" and isinstance(v, list):
                values.update(e for e in v if isinstance(e, str))
            elif k == "const" and isinstance(v, str):
                values.add(v)
            walk(v)
    elif isinstance(x, list):
        for v in x:
            walk(v)


walk(schema)


def token(text):
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


print("# libFuzzer dictionary for fuzz_config, from `alula schema` (fuzz/make_dict.py)")
for k in sorted(keys):
    print(token('"' + k + '":'))
for v in sorted(values):
    print(token('"' + v + '"'))
for t in ["\x00/", "\x00/constants/", "\x00/analysis/", "=", "/-=", "$MeshFormat",
          "$Nodes", "$EndNodes", "$Elements", "$EndElements", "$PhysicalNames",
          "$Entities"]:
    print(token(t).replace("\x00", "\\x00"))
