"""Configuration: YAML loading and JSON-schema validation with messages naming key and range.

The same schemas in ``config/schema/`` are used by the Snakefile (``validate``) and by every CLI
stage, so bad input stops before any work starts.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Mapping
from pathlib import Path

import jsonschema
import yaml

SCHEMA_DIR_ENV = "HYPOIDLAB_SCHEMA_DIR"


class ConfigError(ValueError):
    """Invalid configuration; the message names the offending key and the allowed range."""


def schema_dir() -> Path:
    """``config/schema`` of the repository this package is installed from."""
    import os

    env = os.environ.get(SCHEMA_DIR_ENV)
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[2] / "config" / "schema"


class _Loader(yaml.SafeLoader):
    """Safe YAML loader that also reads numbers like ``1e-08`` as floats: YAML 1.1 (PyYAML)
    wants a dot in the mantissa and would read them as strings; YAML 1.2 and JSON do not."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def load_yaml(path: str | Path) -> dict:
    """A YAML (or JSON) file holding a mapping."""
    path = Path(path)
    if path.is_dir():
        raise ConfigError(f"{path} is a folder, not a config file")
    if not path.is_file():
        raise ConfigError(f"config file not found: {path}")
    with path.open(encoding="utf-8") as fh:
        try:
            data = yaml.load(fh, Loader=_Loader)
        except yaml.YAMLError as exc:
            raise ConfigError(f"{path}: not valid YAML: {exc}") from exc
        except UnicodeDecodeError as exc:
            raise ConfigError(f"{path}: not a YAML text file (UTF-8): {exc}") from exc
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping at top level")
    return data


def _range(s: Mapping) -> list[str]:
    """The bounds, enum and type of one schema, as short phrases."""
    rng = []
    if "minimum" in s:
        rng.append(f">= {s['minimum']}")
    if "exclusiveMinimum" in s:
        rng.append(f"> {s['exclusiveMinimum']}")
    if "maximum" in s:
        rng.append(f"<= {s['maximum']}")
    if "exclusiveMaximum" in s:
        rng.append(f"< {s['exclusiveMaximum']}")
    if "enum" in s:
        rng.append(f"one of {s['enum']}")
    if "const" in s:
        rng.append(repr(s["const"]))
    return rng


def _alternative(alt: Mapping) -> str:
    """One alternative of an anyOf/oneOf: its type and range, for an array its length and items."""
    words = [str(alt.get("type", "")), *_range(alt)]
    if alt.get("type") == "array":
        lo, hi = alt.get("minItems"), alt.get("maxItems")
        if lo is not None and lo == hi:
            words.append(f"of {lo}")
        items = alt.get("items")
        if isinstance(items, Mapping):
            words.append(" ".join([str(items.get("type", "")), *_range(items)]).strip())
    return " ".join(w for w in words if w)


def _describe(error: jsonschema.ValidationError, where: str) -> str:
    key = ".".join(str(p) for p in error.absolute_path) or "(top level)"
    s = error.schema if isinstance(error.schema, dict) else {}
    rng = _range(s)
    message = error.message
    if "type" in s and error.validator == "type":
        rng.append(f"type {s['type']}")
    if error.validator == "additionalProperties" and isinstance(s.get("properties"), Mapping):
        rng.append("keys " + ", ".join(sorted(s["properties"])))
    if error.validator == "not" and error.validator_value == {"multipleOf": 2}:
        message, rng = f"{error.instance!r} is even", [*rng, "odd integers"]
    sep = ", "
    if error.validator in ("anyOf", "oneOf"):  # each alternative with its type and range
        sep = "; or "
        rng += [_alternative(alt) for alt in s.get(error.validator, []) if isinstance(alt, Mapping)]
    allowed = f" (allowed: {sep.join(rng)})" if rng else ""
    return f"{where}: key '{key}': {message}{allowed}"


def _non_finite(data, key: str = "") -> list[tuple[str, float]]:
    """(key path, value) of every NaN or infinite number in ``data`` (JSON Schema ranges cannot
    reject them: every comparison with NaN is false)."""
    if isinstance(data, Mapping):
        return [bad for k, v in data.items() for bad in _non_finite(v, f"{key}.{k}" if key else str(k))]
    if isinstance(data, (list, tuple)):
        return [bad for i, v in enumerate(data) for bad in _non_finite(v, f"{key}.{i}" if key else str(i))]
    if isinstance(data, float) and not math.isfinite(data):
        return [(key or "(top level)", data)]
    return []


def validate(data: Mapping, schema_name: str, where: str = "config") -> dict:
    """Validate ``data`` against ``config/schema/<schema_name>.schema.yaml``; fill defaults.

    Raises :class:`ConfigError` listing every violation with key path and allowed range.
    """
    schema = load_yaml(schema_dir() / f"{schema_name}.schema.yaml")
    validator_cls = jsonschema.validators.validator_for(schema)
    validator = _with_defaults(validator_cls)(schema)
    bad = _non_finite(data)
    if bad:
        raise ConfigError("invalid input\n  " + "\n  ".join(
            f"{where}: key '{key}': {value!r} is not a finite number" for key, value in bad))
    data = json.loads(json.dumps(data))  # plain builtins, detached copy
    errors = sorted(validator.iter_errors(data), key=lambda e: list(e.absolute_path))
    if errors:
        raise ConfigError("invalid input\n  " + "\n  ".join(_describe(e, where) for e in errors))
    return data


def _with_defaults(validator_cls):
    """A validator that fills ``default`` values of object properties while validating."""
    validate_properties = validator_cls.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for prop, sub in properties.items():
                if isinstance(sub, dict) and "default" in sub:
                    instance.setdefault(prop, sub["default"])
        yield from validate_properties(validator, properties, instance, schema)

    return jsonschema.validators.extend(validator_cls, {"properties": set_defaults})


def parse_params(text: str) -> dict:
    """Stage parameters from the CLI: JSON text, or ``@file`` with JSON or YAML."""
    if text.startswith("@"):
        return load_yaml(text[1:])
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ConfigError(f"--params is not valid JSON: {exc}") from exc
    if not isinstance(data, dict):
        raise ConfigError("--params must be a JSON object")
    return data
