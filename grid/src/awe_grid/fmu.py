"""A thin, validating wrapper around one instance of the AweTurbine FMU (fmpy).

The FMU's own model description is the source of truth for the variable names,
types, bounds and enumeration items; this module checks every parameter
against it *before* the FMU is instantiated, so that a bad configuration fails
with a message naming the parameter instead of a bare ``fmi2Error``.
"""

from __future__ import annotations

import math
import os
import shutil
import weakref
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

from awe.files import MAX_FMU_BYTES
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from . import fmilog
from .errors import ConfigError
from .paths import default_fmu_path
from .settings import check_input_file

#: Number of gates of the FMU's wind inputs (``wind[1]..wind[18]``).
GATES = 18


@dataclass(frozen=True)
class Var:
    """One scalar variable of the model description."""

    name: str
    vr: int
    type: str  # "Real", "Integer", "Enumeration", "Boolean"
    causality: str
    unit: str | None
    min: float | None
    max: float | None
    start: Any
    # Enumeration items name -> value (for Enumeration variables).
    items: Mapping[str, int] | None = None


class FmuDescription:
    """The FMU file, its model description and its extracted directory.

    One description (and one extraction) is shared by every instance a
    simulator creates.
    """

    def __init__(self, path: str | os.PathLike[str] | None = None):
        path = Path(path) if path is not None else default_fmu_path()
        if not path.exists():
            raise ConfigError(
                f"AweTurbine FMU not found at {path}: build it with scripts/package-fmu "
                "(it writes target/fmu/AweTurbine.fmu) or set AWE_FMU / the simulator's "
                "'fmu' parameter to its path"
            )
        check_input_file(path, "AweTurbine FMU", MAX_FMU_BYTES, "MAX_FMU_BYTES")
        if not zipfile.is_zipfile(path):
            raise ConfigError(f"AweTurbine FMU {path} is not an FMU: not a zip archive")
        self.path = path
        try:
            self.md = read_model_description(str(path))
        except Exception as e:  # fmpy raises KeyError, XML and validation errors of its own
            raise ConfigError(f"AweTurbine FMU {path}: no valid modelDescription.xml ({type(e).__name__}: {e})") from None
        if self.md.fmiVersion != "2.0":
            # The FMI 3.0 FMU of the same model has arrays where this wrapper
            # (fmpy's FMU2Slave) sets and gets scalars: say which one to take.
            raise ConfigError(
                f"AweTurbine FMU {path} is an FMI {self.md.fmiVersion} FMU; the grid examples take the FMI 2.0 one "
                "(AweTurbine.fmu, which scripts/package-fmu writes beside AweTurbine-fmi3.fmu)"
            )
        if self.md.coSimulation is None:
            raise ConfigError(f"{path} is not a Co-Simulation FMU")
        self.model_identifier = self.md.coSimulation.modelIdentifier
        self._unzipdir: str | None = None
        self.vars: dict[str, Var] = {}
        for v in self.md.modelVariables:
            items = None
            if v.type == "Enumeration" and v.declaredType is not None:
                items = {it.name: int(it.value) for it in v.declaredType.items}
            unit = v.unit or (v.declaredType.unit if v.declaredType is not None else None)
            self.vars[v.name] = Var(
                name=v.name,
                vr=v.valueReference,
                type=v.type,
                causality=v.causality,
                unit=unit,
                min=_num(v.min),
                max=_num(v.max),
                start=v.start,
                items=items,
            )
        self.parameters = [n for n, v in self.vars.items() if v.causality == "parameter"]
        self.outputs = [n for n, v in self.vars.items() if v.causality == "output"]
        for required in ("tau", "controller", "wind[1]", "altitude_setpoint", "net_power", "energy", "altitude"):
            if required not in self.vars:
                raise ConfigError(f"{path} has no variable '{required}': not an AweTurbine FMU?")

    @property
    def unzipdir(self) -> str:
        if self._unzipdir is None:
            self._unzipdir = extract(str(self.path))
        return self._unzipdir

    def start_value(self, name: str) -> float:
        v = self.vars[name]
        if v.type in ("Integer", "Enumeration"):
            return int(v.start)
        return float(v.start)

    def parameter_names(self) -> list[str]:
        """Parameter names as accepted by :meth:`resolve` (arrays also as one list-valued name)."""
        names = [n for n in self.parameters if "[" not in n]
        arrays = sorted({n.split("[")[0] for n in self.parameters if "[" in n})
        return names + arrays

    def resolve(self, params: Mapping[str, Any]) -> dict[str, Any]:
        """Validates FMU parameters and expands them to scalar names -> values.

        Accepts the model description's names; per-gate arrays as one list
        (``gate_height=[...]``) or elementwise (``gate_height[3]``);
        enumerations as their item name (``sensor="remote"``, dashes allowed:
        ``controller="expected-energy"``) or value. Raises :class:`ConfigError`
        for unknown names, wrong types, values out of bounds or unknown items.
        """
        out: dict[str, Any] = {}
        for name, value in params.items():
            if not isinstance(name, str):
                raise ConfigError(
                    f"FMU parameter name {name!r} ({type(name).__name__}): expected a str; the AweTurbine FMU's "
                    "parameters are: " + ", ".join(self.parameter_names())
                )
            if name in self.vars:
                pass
            elif any(p.startswith(name + "[") for p in self.parameters):
                if isinstance(value, (str, bytes)) or not hasattr(value, "__len__"):
                    raise ConfigError(f"parameter '{name}' is a per-gate array: give a list of {GATES} values")
                elems = [p for p in self.parameters if p.startswith(name + "[")]
                if len(value) != len(elems):
                    raise ConfigError(f"parameter '{name}' needs {len(elems)} values, got {len(value)}")
                for j, x in enumerate(value):
                    out.update(self.resolve({f"{name}[{j + 1}]": x}))
                continue
            else:
                raise ConfigError(
                    f"unknown FMU parameter '{name}'; the AweTurbine FMU's parameters are: "
                    + ", ".join(self.parameter_names())
                )
            v = self.vars[name]
            if v.causality != "parameter":
                raise ConfigError(f"'{name}' is an FMU {v.causality}, not a parameter")
            out[name] = self._coerce(v, value)
        return out

    def _coerce(self, v: Var, value: Any) -> Any:
        if v.type == "Enumeration":
            assert v.items is not None
            if isinstance(value, str):
                key = value.strip().replace("-", "_")
                if key not in v.items:
                    raise ConfigError(
                        f"parameter '{v.name}' = {value!r}: not one of " + ", ".join(v.items)
                    )
                return v.items[key]
            if isinstance(value, bool) or not isinstance(value, int) or value not in v.items.values():
                raise ConfigError(
                    f"parameter '{v.name}' = {value!r}: give one of " + ", ".join(v.items)
                )
            return int(value)
        if v.type == "Integer":
            if isinstance(value, bool) or not isinstance(value, (int, float)) or int(value) != value:
                raise ConfigError(f"parameter '{v.name}' = {value!r}: an integer is required")
            x: float = int(value)
        elif v.type == "Real":
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ConfigError(f"parameter '{v.name}' = {value!r}: a finite number is required")
            x = float(value)
        else:  # Boolean
            if not isinstance(value, bool):
                raise ConfigError(f"parameter '{v.name}' = {value!r}: True or False is required")
            return value
        unit = f" {v.unit}" if v.unit else ""
        if v.min is not None and x < v.min:
            raise ConfigError(f"parameter '{v.name}' = {x}{unit} is below its minimum {v.min}{unit}")
        if v.max is not None and x > v.max:
            raise ConfigError(f"parameter '{v.name}' = {x}{unit} is above its maximum {v.max}{unit}")
        return x

    def cleanup(self) -> None:
        if self._unzipdir is not None:
            shutil.rmtree(self._unzipdir, ignore_errors=True)
            self._unzipdir = None


def _num(x: Any) -> float | None:
    if x is None:
        return None
    try:
        return float(x)
    except (TypeError, ValueError):
        return None


class TurbineInstance:
    """One running FMU instance: parameters set, initialized, stepped.

    Its FMU messages go to :attr:`log` through the process-wide logger of
    :mod:`awe_grid.fmilog`, by instance name: ``name``, or ``name#2``, ...
    when another live instance in this process already uses ``name``
    (:attr:`instance_name` is the one in use)."""

    def __init__(
        self,
        desc: FmuDescription,
        name: str,
        scalars: Mapping[str, Any],
        start_time: float = 0.0,
        export_limit_kw: float | None = None,
    ):
        self.desc = desc
        self.name = name
        self.time = float(start_time)
        self._freed = False
        # the FMU terminates an instance on fmi2Error: free() then skips fmi2Terminate
        self._failed = False
        #: The FMU's log messages, (status, category, message) each.
        self.log = fmilog.claim(name)
        self.instance_name = self.log.name
        # unregisters the name even if free() is never called
        self._release = weakref.finalize(self, self.log.release)
        self.slave = FMU2Slave(
            guid=desc.md.guid,
            unzipDirectory=desc.unzipdir,
            modelIdentifier=desc.model_identifier,
            instanceName=self.instance_name,
        )
        mark = self.log.mark()
        try:
            self.slave.instantiate(loggingOn=False, callbacks=fmilog.callbacks())
        except Exception as e:  # fmpy raises a bare Exception when fmi2Instantiate returns NULL
            self._release()
            raise ConfigError(f"FMU instance '{name}' could not be instantiated: {self._errors(mark) or e}") from e
        try:
            self.slave.setupExperiment(startTime=self.time)
            self._set(scalars)
            if export_limit_kw is not None:
                # the launch interval's cap, which the FMU samples at fmi2ExitInitializationMode
                if "export_limit" not in desc.vars:
                    raise ConfigError(f"the FMU {desc.path} has no export_limit input: rebuild it (scripts/package-fmu)")
                self.slave.setReal([desc.vars["export_limit"].vr], [float(export_limit_kw)])
            self.slave.enterInitializationMode()
            self.slave.exitInitializationMode()
        except Exception as e:  # fmpy raises FMICallException on fmi2Error
            try:
                self.slave.freeInstance()
            except Exception:
                pass
            self._freed = True
            self._release()
            raise ConfigError(f"FMU instance '{name}' refused its configuration: {self._errors(mark) or e}") from e
        v = desc.vars
        self._wind_vrs = [v[f"wind[{j + 1}]"].vr for j in range(GATES)]
        self._setpoint_vr = v["altitude_setpoint"].vr
        self._export_limit_vr = v["export_limit"].vr if "export_limit" in v else None
        self._real_out = [n for n in desc.outputs if v[n].type == "Real" and "[" not in n]
        self._int_out = [n for n in desc.outputs if v[n].type in ("Integer", "Enumeration") and "[" not in n]
        self._real_out_vrs = [v[n].vr for n in self._real_out]
        self._int_out_vrs = [v[n].vr for n in self._int_out]

    def _set(self, scalars: Mapping[str, Any]) -> None:
        reals = [(self.desc.vars[n].vr, float(x)) for n, x in scalars.items() if self.desc.vars[n].type == "Real"]
        ints = [
            (self.desc.vars[n].vr, int(x))
            for n, x in scalars.items()
            if self.desc.vars[n].type in ("Integer", "Enumeration")
        ]
        if reals:
            self.slave.setReal([r for r, _ in reals], [x for _, x in reals])
        if ints:
            self.slave.setInteger([r for r, _ in ints], [x for _, x in ints])
        bools = [(self.desc.vars[n].vr, bool(x)) for n, x in scalars.items() if self.desc.vars[n].type == "Boolean"]
        if bools:
            self.slave.setBoolean([r for r, _ in bools], [x for _, x in bools])

    def _call(self, what: str, f, *args, **kw):
        """Calls the FMU; an error raises RuntimeError with the FMU's own messages of this call."""
        mark = self.log.mark()
        try:
            return f(*args, **kw)
        except Exception as e:
            self._failed = True
            raise RuntimeError(
                f"FMU instance '{self.name}' failed {what} at t = {self.time} s: {self._errors(mark) or e}"
            ) from e

    def set_wind(self, wind: list[float]) -> None:
        self._call("setting the wind", self.slave.setReal, self._wind_vrs, [float(x) for x in wind])

    def set_setpoint(self, altitude_m: float) -> None:
        self._call("setting altitude_setpoint", self.slave.setReal, [self._setpoint_vr], [float(altitude_m)])

    def set_export_limit(self, cap_kw: float) -> None:
        """Sets the FMU's ``export_limit`` input (kW; >= 1e30 or +inf: none),
        which it samples at its next planning epoch (METHOD.md 14)."""
        if self._export_limit_vr is None:
            raise ConfigError(f"the FMU {self.desc.path} has no export_limit input: rebuild it (scripts/package-fmu)")
        self._call("setting export_limit", self.slave.setReal, [self._export_limit_vr], [float(cap_kw)])

    def get_state(self) -> tuple[Any, float]:
        """The FMU's state now (fmi2GetFMUstate) with its time; free it with :meth:`free_state`."""
        return self._call("saving its state", self.slave.getFMUstate), self.time

    def set_state(self, state: tuple[Any, float]) -> None:
        """Restores a state of :meth:`get_state` (fmi2SetFMUstate), its time too."""
        self._call("restoring its state", self.slave.setFMUstate, state[0])
        self.time = state[1]

    def free_state(self, state: tuple[Any, float]) -> None:
        self._call("freeing a saved state", self.slave.freeFMUstate, state[0])

    def do_step(self, h: float) -> None:
        self._call("its step", self.slave.doStep, currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def _errors(self, mark: int = 0) -> str:
        return "; ".join(self.log.errors(mark))

    def errors(self) -> list[str]:
        """Every error message the FMU logged for this instance."""
        return self.log.errors()

    def warnings(self) -> list[str]:
        return self.log.warnings()

    def outputs(self) -> dict[str, float]:
        out = dict(zip(self._real_out, self.slave.getReal(self._real_out_vrs)))
        out.update(zip(self._int_out, self.slave.getInteger(self._int_out_vrs)))
        return out

    def free(self) -> None:
        """Terminates and frees the instance, then unregisters its log (idempotent)."""
        if self._freed:
            return
        self._freed = True
        try:
            if not self._failed:
                self.slave.terminate()
        except Exception:
            pass  # refused fmi2Terminate (logged by the FMU): the instance is freed all the same
        finally:
            try:
                self.slave.freeInstance()
            finally:
                self._release()
