"""The report's JSON Schema (``report_schema.json``) and the check of a report against it.

Contract: :func:`load_schema` returns the shipped schema (JSON Schema draft 2020-12).
:func:`validate_against_schema` lists every violation as ``"<JSON path>: <message>"`` (empty:
valid) and :func:`check_report` raises ``ValueError`` naming the offending fields; an invalid
schema raises ``ValueError`` too. Validation is the ``jsonschema`` package's, with two
restrictions that JSON itself imposes on what a report may hold: numbers are finite (JSON has no
NaN or infinity, and ``json.dump(allow_nan=False)`` would refuse them at write time), and an
``integer`` is an ``int`` (draft 2020-12 also accepts ``1.0``; the report never writes one).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from functools import cache, lru_cache
from importlib import resources
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from jsonschema.exceptions import ValidationError

__all__ = ["SCHEMA_VERSION", "check_report", "load_schema", "validate_against_schema"]

SCHEMA_VERSION = 1
_MAX_SHOWN = 10  # violations listed in check_report's message


@cache
def _validator_class() -> Any:
    """Draft 2020-12 validator with JSON's finite numbers and ``int`` integers."""
    # Imported on first use: the command line builds its parser from this package, and only a
    # report check needs jsonschema and its dependencies loaded.
    from jsonschema import Draft202012Validator
    from jsonschema.validators import extend

    base = Draft202012Validator.TYPE_CHECKER

    def is_number(checker: Any, value: Any) -> bool:
        return base.is_type(value, "number") and (
            not isinstance(value, float) or math.isfinite(value)
        )

    def is_integer(checker: Any, value: Any) -> bool:
        return isinstance(value, int) and not isinstance(value, bool)

    checker = base.redefine_many({"number": is_number, "integer": is_integer})
    return extend(Draft202012Validator, type_checker=checker)


def load_schema() -> dict[str, Any]:
    """The JSON Schema of a report (``report_schema.json`` next to this module)."""
    text = resources.files("secr_env.analysis").joinpath("report_schema.json").read_text("utf-8")
    return json.loads(text)


@lru_cache(maxsize=8)
def _validator(schema_json: str) -> Any:
    """Validator of the schema serialised as ``schema_json``; the schema is checked once."""
    from jsonschema import SchemaError

    schema = json.loads(schema_json)
    validator_class = _validator_class()
    try:
        validator_class.check_schema(schema)
    except SchemaError as exc:
        raise ValueError(f"invalid JSON Schema at {exc.json_path}: {exc.message}") from exc
    return validator_class(schema)


def _describe(error: ValidationError, root: str) -> str:
    where = root + error.json_path.removeprefix("$")
    value = error.instance
    if error.validator == "type" and isinstance(value, float) and not math.isfinite(value):
        return f"{where}: non-finite number {value!r} (JSON has no NaN or infinity)"
    return f"{where}: {error.message} ({error.validator})"


def validate_against_schema(
    value: Any, schema: Mapping[str, Any], path: str = "$", defs: Mapping[str, Any] | None = None
) -> list[str]:
    """Check ``value`` against the JSON Schema ``schema``; returns the violations (empty: valid).

    Each violation reads ``"<path><JSON path below it>: <message> (<keyword>)"``. ``defs``, if
    given, replaces the ``$defs`` that ``#/$defs/...`` references resolve against (to check a
    value against one sub-schema of a larger one). Numbers must also be finite and integers
    ``int`` (see the module docstring).

    Raises:
        ValueError: ``schema`` is not a valid draft 2020-12 schema.
    """
    full = dict(schema) if defs is None else {**schema, "$defs": dict(defs)}
    validator = _validator(json.dumps(full))
    return [_describe(e, path) for e in validator.iter_errors(value)]


def check_report(report: Mapping[str, Any]) -> None:
    """Raise ``ValueError`` listing every way ``report`` departs from ``report_schema.json``."""
    errors = validate_against_schema(report, load_schema())
    if errors:
        shown = "; ".join(errors[:_MAX_SHOWN])
        more = f" (+{len(errors) - _MAX_SHOWN} more)" if len(errors) > _MAX_SHOWN else ""
        raise ValueError(f"report does not match report_schema.json: {shown}{more}")
