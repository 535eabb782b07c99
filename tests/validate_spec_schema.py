"""Validates JSON specs against schemas/gyrocal_spec_v1.schema.json.

Usage: validate_spec_schema.py SCHEMA SPEC.json [SPEC.json ...]
Exit 0 when every file is valid, 1 otherwise (each problem printed).
"""
import json
import sys

import jsonschema

schema = json.load(open(sys.argv[1]))
jsonschema.Draft202012Validator.check_schema(schema)
validator = jsonschema.Draft202012Validator(schema)
bad = 0
for path in sys.argv[2:]:
    errors = list(validator.iter_errors(json.load(open(path))))
    for e in errors:
        print(f"{path}: {'/'.join(str(p) for p in e.absolute_path)}: {e.message}")
    bad += bool(errors)
sys.exit(1 if bad else 0)
