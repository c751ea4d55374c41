# Gear cases are checked while the DAG is built, so an invalid gear (bad key, value out of
# range, undercut or pointed teeth, impossible blank, a spiral bevel case without the offset the
# machine settings need) stops the run before any job starts.
from hypoidlab.config import ConfigError, validate as _validate
from hypoidlab.geometry.hypoid.blank import load_case as _load_hypoid_case
from hypoidlab.geometry.hypoid.machine import require_offset as _require_offset
from hypoidlab.geometry.spur import load_case as _load_spur_case

try:
    _load_spur_case(config["spur"]["case"])
    _hypoid_case = _load_hypoid_case(config["hypoid"]["case"])
    _require_offset(_hypoid_case)
    # the machine settings of the case, as the machine-settings stage validates them
    _validate(_hypoid_case.get("machine_settings", {}) or {}, "hypoid_settings",
              where=f"{config['hypoid']['case']}: machine_settings")
except ConfigError as _exc:
    raise WorkflowError(f"invalid gear case: {_exc}") from None
