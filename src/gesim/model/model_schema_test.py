#!/usr/bin/env python3
"""docs/model.schema.json is a valid draft 2020-12 schema that accepts every complete example of
docs/model-format.md and rejects typo'd keys and other models that gesim rejects.
Usage: model_schema_test.py DOCS_DIR"""
import json
import re
import sys

import jsonschema
import yaml

docs = sys.argv[1]
schema = json.load(open(f"{docs}/model.schema.json"))
jsonschema.Draft202012Validator.check_schema(schema)
validator = jsonschema.Draft202012Validator(schema)
failures = 0
examples = [b for b in re.findall(r"```yaml\n(.*?)```", open(f"{docs}/model-format.md").read(), re.S)
            if b.startswith("gesim: 1\n")]
for block in examples:
    for error in validator.iter_errors(yaml.safe_load(block)):
        failures += 1
        print(f"{block.splitlines()[1]}: {error.message} at {list(error.path)}")
typo = yaml.safe_load("gesim: 1\nconstraints:\n"
                      "  - {name: c, kind: distance, points: [A, B], lenght: 1}\n")
if not any("lenght" in e.message for e in validator.iter_errors(typo)):
    failures += 1
    print("the schema accepts the unknown key 'lenght'")
# Models the reader or the check rejects, which the schema must reject as well.
rejected = {
    "a typo in scenario": "scenario: {dimt: 12}",
    "threads as a list of lists": "scripts: {threads: [[2, 1]]}",
    "threads with 0 threads": "scripts: {threads: [\"0x1\"]}",
    "an unknown routine": "scenario: {routines: [invert]}",
    "an unknown mode": "config: {mode: fast}",
    "a mechanism group with a size":
        "groups:\n  - {name: g, unknowns: [], equations: [], size: 3}",
    "a mechanism group without unknowns": "groups:\n  - {name: g}",
    "a synthetic group with unknowns": "scenario: {}\ngroups:\n  - {name: g, unknowns: [B]}",
    "points in a synthetic model": "scenario: {}\npoints:\n  - {name: A, fixed: [0, 0, 0]}",
    "groups: auto in a synthetic model": "scenario: {}\ngroups: auto",
    "groups: a word other than auto": "groups: automatic",
}
accepted = {
    "groups: auto in a mechanism": "dimension: 2\ngroups: auto",
}
for what, text in accepted.items():
    for error in validator.iter_errors(yaml.safe_load("gesim: 1\n" + text + "\n")):
        failures += 1
        print(f"the schema rejects {what}: {error.message}")
for what, text in rejected.items():
    if not list(validator.iter_errors(yaml.safe_load("gesim: 1\n" + text + "\n"))):
        failures += 1
        print(f"the schema accepts {what}")
if not any("scenario:" in b for b in examples) or not any("config:" in b for b in examples):
    failures += 1
    print("no example has a scenario or a config")
if len(examples) < 15:
    failures += 1
    print(f"only {len(examples)} examples found")
print(f"{len(examples)} examples, {failures} failures")
sys.exit(1 if failures else 0)
