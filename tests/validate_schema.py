"""Validates gyrocal files (JSON, or YAML for plans and limits) against a
JSON Schema in schemas/.

Usage: validate_schema.py SCHEMA FILE [FILE ...]
Exit 0 when every file is valid, 1 otherwise (each problem printed).
"""
import json
import sys

import jsonschema
import yaml


def load(path):
    with open(path) as f:
        return json.load(f) if path.endswith(".json") else yaml.safe_load(f)


schema = load(sys.argv[1])
jsonschema.Draft202012Validator.check_schema(schema)
validator = jsonschema.Draft202012Validator(schema)
bad = 0
for path in sys.argv[2:]:
    errors = list(validator.iter_errors(load(path)))
    for e in errors:
        print(f"{path}: {'/'.join(str(p) for p in e.absolute_path)}: {e.message}")
    bad += bool(errors)
sys.exit(1 if bad else 0)
