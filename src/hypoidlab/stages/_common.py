"""Arguments and helpers shared by every stage module."""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from ..config import parse_params, validate

#: CF flag attributes of the 0/1 acceptance flags (``passed_*``) of the verification artefacts
ACCEPTANCE_FLAGS = {"flag_values": np.array([0, 1], dtype=np.int8), "flag_meanings": "missed passed"}


def add_params_argument(parser: argparse.ArgumentParser, section: str) -> None:
    parser.add_argument(
        "--params", required=True,
        help=f"the '{section}' config section as JSON text, or @FILE (JSON/YAML); its keys, units "
             "and allowed ranges are in config/schema/*.schema.yaml",
    )


def stage_params(args: argparse.Namespace, schema_name: str, keys=None) -> dict:
    """Parse ``--params`` and validate it against ``config/schema/<schema_name>.schema.yaml``.

    With ``keys`` (the section keys the stage reads, its ``CONFIG_KEYS``) only those are kept, so
    the stage can read no other (a KeyError, never a silent schema default) and its provenance
    records exactly them. The workflow passes each rule the same keys (``params_json(...,
    keys=stage_keys(stage))``), so a config value reruns only the stages that read it.
    """
    params = validate(parse_params(args.params), schema_name, where=f"--params ({schema_name})")
    return params if keys is None else {k: params[k] for k in keys}


class Progress:
    """Minimal progress output on stderr for long stages: ``[stage] i/n message (elapsed)``."""

    def __init__(self, stage: str, total: int):
        self.stage, self.total, self.t0 = stage, total, time.perf_counter()

    def __call__(self, i: int, message: str = "") -> None:
        dt = time.perf_counter() - self.t0
        print(f"[{self.stage}] {i}/{self.total} {message} ({dt:.1f} s)", file=sys.stderr, flush=True)
