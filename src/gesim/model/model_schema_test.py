#!/usr/bin/env python3
"""docs/model.schema.json is a valid draft 2020-12 schema that accepts every complete example of
docs/model-format.md and rejects a typo'd key. Usage: model_schema_test.py DOCS_DIR"""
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
if len(examples) < 11:
    failures += 1
    print(f"only {len(examples)} examples found")
print(f"{len(examples)} examples, {failures} failures")
sys.exit(1 if failures else 0)
