"""Config validation: errors name the key and the allowed range; defaults are filled."""

import pytest

from hypoidlab.config import ConfigError, parse_params, validate


@pytest.fixture
def schema_dir(tmp_path, monkeypatch):
    (tmp_path / "demo.schema.yaml").write_text(
        "type: object\n"
        "required: [module]\n"
        "additionalProperties: false\n"
        "properties:\n"
        "  module: {type: number, exclusiveMinimum: 0}\n"
        "  alpha: {type: number, minimum: 10, maximum: 35, default: 20}\n"
        "  teeth: {type: integer, minimum: 1, not: {multipleOf: 2}}\n"
        "  orders:\n"
        "    type: array\n"
        "    items:\n"
        "      anyOf:\n"
        "        - {type: integer, minimum: 0, maximum: 32}\n"
        "        - {type: string, enum: [selected]}\n"
    )
    monkeypatch.setenv("HYPOIDLAB_SCHEMA_DIR", str(tmp_path))
    return tmp_path


def test_defaults_filled(schema_dir):
    assert validate({"module": 3.0}, "demo") == {"module": 3.0, "alpha": 20}


def test_range_named(schema_dir):
    with pytest.raises(ConfigError, match=r"key 'alpha'.*allowed: >= 10, <= 35"):
        validate({"module": 3.0, "alpha": 40}, "demo")


def test_negative_and_missing_named(schema_dir):
    with pytest.raises(ConfigError, match=r"key 'module'.*allowed: > 0"):
        validate({"module": -3.0}, "demo")
    with pytest.raises(ConfigError, match="'module' is a required property"):
        validate({}, "demo")


def test_alternatives_named(schema_dir):
    with pytest.raises(ConfigError, match=r"key 'orders.1'.*allowed: integer >= 0 <= 32; or string one of "
                                          r"\['selected'\]"):
        validate({"module": 3.0, "orders": [2, "x"]}, "demo")


def test_unknown_key_lists_the_allowed_ones_and_odd_is_named(schema_dir):
    with pytest.raises(ConfigError, match=r"'modul' was unexpected.*keys alpha, module, orders, teeth"):
        validate({"module": 3.0, "modul": 3.0}, "demo")
    with pytest.raises(ConfigError, match=r"key 'teeth': 4 is even \(allowed: >= 1, odd integers\)"):
        validate({"module": 3.0, "teeth": 4}, "demo")


def test_wrong_type_named(schema_dir):
    with pytest.raises(ConfigError, match=r"key 'module'.*type number"):
        validate({"module": "three"}, "demo")


def test_params_parsing(tmp_path):
    assert parse_params('{"a": 1}') == {"a": 1}
    f = tmp_path / "p.yaml"
    f.write_text("a: 2\n")
    assert parse_params(f"@{f}") == {"a": 2}
    with pytest.raises(ConfigError, match="not valid JSON"):
        parse_params("{a:")


def test_params_file_reads_exponents_without_a_dot(tmp_path):
    """JSON and YAML parameter files give 1e-08 as a number (PyYAML's YAML 1.1 default would give
    the string '1e-08', which the schema then refuses)."""
    from hypoidlab.config import load_yaml

    (tmp_path / "p.json").write_text('{"rtol": 1e-08, "atol": 1E-10, "n": 3, "name": "1e5x"}')
    (tmp_path / "p.yaml").write_text("rtol: 1e-08\natol: -2.5e+3\nn: 3\nname: 1e5x\n")
    for name in ("p.json", "p.yaml"):
        data = parse_params(f"@{tmp_path / name}")
        assert data["rtol"] == 1e-08 and isinstance(data["n"], int) and data["name"] == "1e5x"
    assert load_yaml(tmp_path / "p.yaml")["atol"] == -2500.0


def test_non_finite_numbers_named(schema_dir):
    """JSON Schema ranges cannot reject NaN (every comparison is false): refused by name."""
    with pytest.raises(ConfigError, match=r"key 'alpha': nan is not a finite number"):
        validate({"module": 3.0, "alpha": float("nan")}, "demo")
    with pytest.raises(ConfigError, match=r"key 'module': inf is not a finite number"):
        validate({"module": float("inf")}, "demo")


def test_malformed_yaml_named(tmp_path):
    f = tmp_path / "case.yaml"
    f.write_text("module: [3.0\nteeth: 5\n")
    with pytest.raises(ConfigError, match=r"case.yaml: not valid YAML"):
        parse_params(f"@{f}")
    f.write_bytes(b"\x89HDF\r\n\x1a\n\x00\xff")  # an artefact given as a case file
    with pytest.raises(ConfigError, match=r"case.yaml: not a YAML text file"):
        parse_params(f"@{f}")
    with pytest.raises(ConfigError, match="is a folder, not a config file"):
        parse_params(f"@{tmp_path}")


def test_contact_refinement_one_factor_or_two():
    """hypoid.ltca.contact_refinement: an integer or [profile, face], each 1 … 4 (real schema)."""
    base = {"loads": [100.0]}
    for ok in (1, 2, [2, 1], [1, 4]):
        assert validate(dict(base, contact_refinement=ok), "hypoid_ltca")["contact_refinement"] == ok
    for bad in (0, 5, [0, 1], [1, 2, 3], [2]):
        with pytest.raises(ConfigError, match="contact_refinement"):
            validate(dict(base, contact_refinement=bad), "hypoid_ltca")
    with pytest.raises(ConfigError, match=r"integer >= 1 <= 4; or array of 2 integer >= 1 <= 4"):
        validate(dict(base, contact_refinement=[0, 1]), "hypoid_ltca")
