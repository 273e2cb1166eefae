"""The fleet file: vehicle types with their payloads and speeds, validated (pydantic).

A fleet file (``docs/fleets.md``) lists ``[[fleet.vehicle]]`` tables: a vehicle (a preset or a
vehicle file; a two-contact model or a whole vehicle), how many pass (``count`` per day, or a
``share`` of the fleet), its payload factors and its speeds (a list with weights, or a mean and
a standard deviation sampled at Gauss-Hermite points). :func:`load_fleet` reads and validates
it into a :class:`Fleet`: one :class:`FleetEntry` per vehicle type, each with its
:class:`Case` s (one payload and one speed, with its weight). Bad input is answered here, once,
in one line naming the file and the field (``fleet.vehicle[2].speed_kmh``).

P_ref, the reference wheel load of the aggregate force ((F2) of
:mod:`pitchroll.pavement.fleet.statistics`), is the wheel load of the standard axle: the
ESAL's 18-kip (80.07 kN) single axle [AASHTO1993]_ carried on two wheel paths, so P_ref =
40.03 kN per wheel path (:data:`REFERENCE_WHEEL_LOAD_N`; a fleet file may set
``reference_wheel_load``).

References
----------
.. [AASHTO1993] AASHTO, "Guide for Design of Pavement Structures" (1993), Appendix D.
"""

from __future__ import annotations

import functools
import math
import os
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import BaseModel, ConfigDict, ValidationError, field_validator, model_validator

from pitchroll.base.errors import PitchrollError, VehicleError, unknown_key_message
from pitchroll.base.files import read_toml
from pitchroll.base.limits import MAX_SPEED_KMH, MIN_SPEED_KMH, spacing_problem, speed_problem
from pitchroll.base.names import QUANTITIES
from pitchroll.pavement.damage.aashto import STANDARD_AXLE_N
from pitchroll.pavement.damage.payload import (
    DEFAULT_PAYLOAD_FRACTION,
    MAX_PAYLOAD_FACTOR,
    payload_problem,
)

FArray = NDArray[np.float64]

#: Wheel load of the standard axle, P_ref: the ESAL's 18-kip (80.07 kN) single axle on two
#: wheel paths [N] ([AASHTO1993]_).
REFERENCE_WHEEL_LOAD_N = STANDARD_AXLE_N / 2.0
#: Gauss-Hermite points a speed given by mean and standard deviation is sampled at.
DEFAULT_SPEED_POINTS = 3

ModelName = Literal["axle", "bicycle", "quarter", "vehicle"]

#: Most passages per day one fleet entry may count [-]: a motorway lane carries some 10^4
#: heavy vehicles a day; 10^9 is far above any road and keeps the aggregate (F2) finite.
MAX_COUNT_PER_DAY = 1e9
#: Most vehicle types (``[[fleet.vehicle]]`` entries) of one fleet file [-]: real fleets have
#: a few dozen (the FHWA's 13 classes); each entry reads and checks a vehicle.
MAX_FLEET_ENTRIES = 500
#: Most cases (payloads x speeds, over all entries) of one fleet [-]: each case is one solve
#: on every road, and keeps its loads along the road.
MAX_FLEET_CASES = 10_000
#: Shares of the fleet (``share``) must sum to 1 within this [-].
SHARE_SUM_TOLERANCE = 1e-6
#: Smallest and largest ``reference_wheel_load`` P_ref [N]: from the per-unit IRI golden car's
#: wheel (about 10 N) down to 1 N, up to 250 times the standard wheel; far outside,
#: (P / P_ref)^n leaves floating point.
REFERENCE_WHEEL_LOAD_RANGE_N = (1.0, 1e7)



class _Entry(BaseModel):
    """One ``[[fleet.vehicle]]`` table (SI except the speeds, in km/h as in the file)."""

    model_config = ConfigDict(strict=True, extra="forbid", frozen=True)

    vehicle: str
    name: str | None = None
    model: Literal["axle", "bicycle", "quarter", "vehicle"] | None = None
    spacing: float | None = None
    count: float | None = None
    share: float | None = None
    payload: tuple[float, ...] = (1.0,)
    payload_weights: tuple[float, ...] | None = None
    payload_fraction: float = DEFAULT_PAYLOAD_FRACTION
    distribution: Literal["uniform", "concentrated", "split"] | None = None
    speed_kmh: tuple[float, ...] | None = None
    speed_weights: tuple[float, ...] | None = None
    speed_mean_kmh: float | None = None
    speed_std_kmh: float | None = None
    speed_points: int = DEFAULT_SPEED_POINTS

    @field_validator("payload", "speed_kmh", "payload_weights", "speed_weights", mode="before")
    @classmethod
    def _listify(cls, value: Any) -> Any:
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            return (float(value),)
        if isinstance(value, list):
            return tuple(value)
        return value

    @field_validator("vehicle")
    @classmethod
    def _non_empty(cls, value: str) -> str:
        if not value.strip():
            raise ValueError("must name a preset or a vehicle file")
        return value

    @field_validator("count")
    @classmethod
    def _count(cls, value: float | None) -> float | None:
        if value is not None and not (math.isfinite(value) and 0 < value <= MAX_COUNT_PER_DAY):
            raise ValueError(f"must be a number of passages per day in (0, {MAX_COUNT_PER_DAY:g}]")
        return value

    @field_validator("spacing")
    @classmethod
    def _spacing(cls, value: float | None) -> float | None:
        problem = None if value is None else spacing_problem(value)  # as the CLI's --spacing
        if problem:
            raise ValueError(problem)
        return value

    @field_validator("speed_mean_kmh")
    @classmethod
    def _mean_speed(cls, value: float | None) -> float | None:
        problem = None if value is None else speed_problem(value)  # as the CLI's --speed
        if problem:
            raise ValueError(problem)
        return value

    @field_validator("share")
    @classmethod
    def _share(cls, value: float | None) -> float | None:
        if value is not None and not (math.isfinite(value) and 0 < value <= 1):
            raise ValueError("must lie in (0, 1]")
        return value

    @field_validator("speed_std_kmh")
    @classmethod
    def _std(cls, value: float | None) -> float | None:
        if value is not None and not (math.isfinite(value) and value >= 0):
            raise ValueError("must be a number >= 0")
        return value

    @field_validator("payload")
    @classmethod
    def _payloads(cls, value: tuple[float, ...]) -> tuple[float, ...]:
        if not value or any(not (math.isfinite(v) and 0 < v <= MAX_PAYLOAD_FACTOR)
                            for v in value):  # damage's range (damage.payload_problem)
            raise ValueError(f"must be one or more payload factors in "
                             f"(0, {MAX_PAYLOAD_FACTOR:g}]")
        return value

    @field_validator("speed_kmh")
    @classmethod
    def _speeds(cls, value: tuple[float, ...] | None) -> tuple[float, ...] | None:
        if value is not None and (not value or any(speed_problem(v) for v in value)):
            raise ValueError(  # the CLI's --speed range (limits.speed_problem)
                f"must be one or more speeds in [{MIN_SPEED_KMH:g}, {MAX_SPEED_KMH:g}] km/h")
        return value

    @field_validator("payload_weights", "speed_weights")
    @classmethod
    def _weights(cls, value: tuple[float, ...] | None) -> tuple[float, ...] | None:
        if value is not None and (
            any(not (math.isfinite(v) and v >= 0) for v in value) or sum(value) <= 0
        ):
            raise ValueError("must be numbers >= 0 with a positive sum")
        return value

    @field_validator("payload_fraction")
    @classmethod
    def _fraction(cls, value: float) -> float:
        if not (math.isfinite(value) and 0 <= value < 1):
            raise ValueError("must lie in [0, 1)")
        return value

    @field_validator("speed_points")
    @classmethod
    def _points(cls, value: int) -> int:
        if not 1 <= value <= 9:
            raise ValueError("must be an integer in 1-9")
        return value

    @model_validator(mode="after")
    def _consistent(self) -> _Entry:
        if (self.count is None) == (self.share is None):
            raise ValueError("count: give exactly one of count (passages per day) or share")
        if self.model == "bicycle" and self.spacing is None:
            raise ValueError("spacing: the bicycle model needs spacing (m)")
        if self.model not in (None, "bicycle") and self.spacing is not None:
            raise ValueError("spacing: applies to model = \"bicycle\" only")
        if self.payload_weights is not None and len(self.payload_weights) != len(self.payload):
            raise ValueError(
                f"payload_weights: {len(self.payload_weights)} weights for "
                f"{len(self.payload)} payload factors"
            )
        if self.speed_kmh is not None and self.speed_mean_kmh is not None:
            raise ValueError("speed_kmh: give speed_kmh or speed_mean_kmh, not both")
        if self.speed_kmh is None and self.speed_mean_kmh is None:
            raise ValueError("speed_kmh: missing (give speed_kmh or speed_mean_kmh)")
        if self.speed_weights is not None:
            if self.speed_kmh is None:
                raise ValueError("speed_weights: go with speed_kmh")
            if len(self.speed_weights) != len(self.speed_kmh):
                raise ValueError(
                    f"speed_weights: {len(self.speed_weights)} weights for "
                    f"{len(self.speed_kmh)} speeds"
                )
        if self.speed_std_kmh is not None and self.speed_mean_kmh is None:
            raise ValueError("speed_std_kmh: goes with speed_mean_kmh")
        if self.speed_mean_kmh is not None:
            reach = _hermite(self.speed_points)[0].max() * (self.speed_std_kmh or 0.0)
            low, high = self.speed_mean_kmh - reach, self.speed_mean_kmh + reach
            if speed_problem(low) or speed_problem(high):
                raise ValueError(
                    f"speed_std_kmh: its sample points {low:.3g}-{high:.3g} km/h must lie in "
                    f"[{MIN_SPEED_KMH:g}, {MAX_SPEED_KMH:g}] km/h; use a smaller standard "
                    "deviation or fewer speed_points"
                )
        # the rule damage --payload-factor/--payload-fraction follows (damage.payload_problem)
        if any(payload_problem(p, self.payload_fraction) for p in self.payload):
            raise ValueError(
                f"payload_fraction: 0 (no payload) makes the payload factors "
                f"{list(self.payload)} do nothing; give payload_fraction > 0 or payload = 1"
            )
        return self


class _FleetTable(BaseModel):
    model_config = ConfigDict(strict=True, extra="forbid", frozen=True)

    name: str | None = None
    reference_wheel_load: float = REFERENCE_WHEEL_LOAD_N
    vehicle: tuple[_Entry, ...]

    @field_validator("vehicle", mode="before")
    @classmethod
    def _tuple(cls, value: Any) -> Any:
        return tuple(value) if isinstance(value, list) else value

    @field_validator("reference_wheel_load")
    @classmethod
    def _ref(cls, value: float) -> float:
        low, high = REFERENCE_WHEEL_LOAD_RANGE_N
        if not (math.isfinite(value) and low <= value <= high):
            raise ValueError(f"must be a wheel load in [{low:g}, {high:g}] N")
        return value

    @model_validator(mode="after")
    def _entries(self) -> _FleetTable:
        if not self.vehicle:
            raise ValueError("vehicle: the fleet needs at least one [[fleet.vehicle]]")
        kinds = {e.count is None for e in self.vehicle}
        if len(kinds) > 1:
            raise ValueError("vehicle: use count in every entry or share in every entry")
        if kinds == {True}:  # shares of one fleet: they add up to the whole fleet
            total = math.fsum(float(e.share or 0.0) for e in self.vehicle)
            if abs(total - 1.0) > SHARE_SUM_TOLERANCE:
                raise ValueError(
                    f"vehicle: the entries' shares of the fleet sum to {total:.10g}, not 1 (within "
                    f"{SHARE_SUM_TOLERANCE:g}); give shares that add up to 1, or counts"
                )
        return self


def _hermite(points: int) -> tuple[FArray, FArray]:
    """Probabilists' Gauss-Hermite nodes and weights (normalized to sum 1) [-]."""
    nodes, weights = np.polynomial.hermite_e.hermegauss(points)
    return np.asarray(nodes, dtype=float), np.asarray(weights / weights.sum(), dtype=float)


@dataclass(frozen=True)
class Case:
    """One payload and speed of a vehicle type, with its weight.

    Attributes
    ----------
    payload_factor : float
        Payload multiplier F [-] (1 = legal load).
    speed_m_s : float
        [m/s].
    weight : float
        Passages per day (or share) of this case [-].
    """

    payload_factor: float
    speed_m_s: float
    weight: float


@dataclass(frozen=True)
class FleetEntry:
    """A vehicle type of the fleet: the vehicle, how it is modelled, and its cases.

    Attributes
    ----------
    label : str
        Unique name of the type (the file's ``name`` or vehicle and model).
    vehicle : Vehicle or whole-vehicle description
    model : str
        ``axle``, ``bicycle``, ``quarter`` or ``vehicle`` (a whole vehicle).
    spacing_m : float or None
        Contact spacing of the bicycle model [m].
    cases : tuple of Case
        Payloads x speeds with weights that sum to the entry's count (or share).
    payload_fraction : float
        Share of the legal sprung mass that is payload [-].
    distribution : str or None
        How the payload lies (``damage.loaded_vehicle``).
    """

    label: str
    vehicle: Any
    model: str
    spacing_m: float | None
    cases: tuple[Case, ...]
    payload_fraction: float = DEFAULT_PAYLOAD_FRACTION
    distribution: str | None = None

    @property
    def weight(self) -> float:
        """Passages per day (or share) of the type [-]."""
        return float(sum(c.weight for c in self.cases))

    @functools.cached_property
    def description(self) -> Any:
        """The type's one vehicle description
        (:class:`~pitchroll.vehicles.assembly.AssembledVehicle`, by
        :func:`pitchroll.vehicles.loading.load`): the vehicle as `model` (the bicycle model at
        `spacing_m`), at the legal load."""
        from pitchroll.vehicles.loading import load

        return load(self.vehicle, model=self.model,
                    spacing_m=self.spacing_m if self.model == "bicycle" else None)


@dataclass(frozen=True)
class Fleet:
    """A validated fleet: vehicle types with their cases.

    Attributes
    ----------
    entries : tuple of FleetEntry
    reference_wheel_load_N : float
        P_ref of (F2) [N].
    name : str
    source : str
        The fleet file (or ``<fleet>``).
    per : str
        ``"day"`` (counts) or ``"share"``.
    """

    entries: tuple[FleetEntry, ...]
    reference_wheel_load_N: float = REFERENCE_WHEEL_LOAD_N
    name: str = "fleet"
    source: str = "<fleet>"
    per: str = "day"

    @property
    def n_cases(self) -> int:
        """Vehicle-payload-speed combinations (one spectral solution each)."""
        return sum(len(e.cases) for e in self.entries)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready description of the fleet, named by the glossary
        (:mod:`pitchroll.base.names`): bare keys, their units in ``units`` (``speed`` in km/h as
        the fleet file gives it, ``speed_m_s`` beside it)."""
        return {
            "name": self.name,
            "source": self.source,
            "reference_wheel_load": self.reference_wheel_load_N,
            "weights_per": self.per,
            "types": [
                {
                    "label": e.label,
                    "model": e.model,
                    "spacing": e.spacing_m,
                    "weight": e.weight,
                    "cases": [
                        {"payload_factor": c.payload_factor, "speed": c.speed_m_s * 3.6,
                         "speed_m_s": c.speed_m_s, "weight": c.weight}
                        for c in e.cases
                    ],
                }
                for e in self.entries
            ],
            "units": {k: QUANTITIES[k].unit for k in (
                "reference_wheel_load", "spacing", "speed", "speed_m_s")} | {
                "weight": "-", "payload_factor": "-"},
        }


def _pydantic_message(path: str, exc: ValidationError) -> str:
    errors = exc.errors()
    # an unknown key first: a misspelt key is also a missing one, and its name is the clue
    err = next((e for e in errors if e["type"] == "extra_forbidden"), errors[0])
    loc = [str(p) for p in err["loc"]]
    where = "fleet"
    rest = list(loc)
    if rest[:1] == ["vehicle"] and len(rest) > 1 and rest[1].isdigit():
        where += f".vehicle[{int(rest[1]) + 1}]"
        rest = rest[2:]
    msg = err["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
        if ": " in msg and not rest:
            key, msg = msg.split(": ", 1)
            rest = [key]
    rest = [r for r in rest if not r.isdigit() and r not in ("tuple[float, ...]", "function-after")]
    name = ".".join([where, *rest[:1]])
    if err["type"] == "extra_forbidden":
        fields = _Entry.model_fields if "vehicle[" in where else _FleetTable.model_fields
        return unknown_key_message(f"{path}: {where}", rest[0] if rest else "?", fields)
    if err["type"] == "missing":
        return f"{path}: {name}: missing"
    shown = err.get("input")
    got = "" if isinstance(shown, dict) or err["type"].startswith("value_error") and not rest \
        else f", got {shown!r}"
    return f"{path}: {name}: {msg}{got}"


def fleet_from_dict(data: dict[str, Any], source: str = "<fleet>",
                    base_dir: Path | None = None) -> Fleet:
    """Validate a parsed fleet document (``{"fleet": {...}}``) and load its vehicles.

    Parameters
    ----------
    data : dict
        The TOML document.
    source : str
        Name used in error messages.
    base_dir : Path, optional
        Folder that relative vehicle file names are taken from (the fleet file's).

    Raises
    ------
    VehicleError
        One line naming `source` and the field (``fleet.vehicle[2].speed_kmh``).

    Examples
    --------
    >>> fleet = fleet_from_dict({"fleet": {"vehicle": [
    ...     {"vehicle": "seed-truck-axle", "model": "quarter", "count": 10,
    ...      "speed_kmh": [60.0, 80.0]}]}})
    >>> entry = fleet.entries[0]
    >>> entry.label, entry.weight, [round(c.speed_m_s * 3.6, 9) for c in entry.cases]
    ('seed-truck-axle (quarter)', 10.0, [60.0, 80.0])
    """
    extra = set(data) - {"fleet"}
    if "fleet" not in data or not isinstance(data["fleet"], dict):
        raise VehicleError(f"{source}: missing the [fleet] table with [[fleet.vehicle]] entries")
    if extra:
        raise VehicleError(unknown_key_message(f"{source}: top level", sorted(extra)[0],
                                               ["fleet"]))
    _check_size(data["fleet"], source)
    try:
        table = _FleetTable.model_validate(data["fleet"])
    except ValidationError as exc:
        raise VehicleError(_pydantic_message(source, exc)) from None
    entries: list[FleetEntry] = []
    seen: dict[str, int] = {}
    for i, e in enumerate(table.vehicle):
        where = f"{source}: fleet.vehicle[{i + 1}]"
        vehicle, whole = _load_vehicle(e.vehicle, base_dir, where)
        if whole:
            if e.model not in (None, "vehicle"):
                raise VehicleError(
                    f"{where}.model: '{e.vehicle}' is a whole vehicle; leave model out "
                    f"(or \"vehicle\"), got {e.model!r}"
                )
            model = "vehicle"
            if e.distribution is not None:
                raise VehicleError(
                    f"{where}.distribution: '{e.vehicle}' is a whole vehicle, whose payload "
                    "lies on one body (its mass and inertias scale); leave distribution out "
                    f"(it sets the seed's two-contact models' beta), got {e.distribution!r}"
                )
        else:
            if e.model in (None, "vehicle"):
                raise VehicleError(
                    f"{where}.model: '{e.vehicle}' is a two-contact vehicle; give model = "
                    "\"axle\", \"bicycle\" or \"quarter\""
                )
            model = e.model
        base = str(e.name or (f"{getattr(vehicle, 'name', e.vehicle)}" +
                              ("" if model == "vehicle" else f" ({model})")))
        seen[base] = seen.get(base, 0) + 1
        label = base if seen[base] == 1 else f"{base} #{seen[base]}"
        entries.append(FleetEntry(
            label=label, vehicle=vehicle, model=model, spacing_m=e.spacing,
            cases=_cases(e), payload_fraction=e.payload_fraction, distribution=e.distribution,
        ))
    per = "day" if table.vehicle[0].count is not None else "share"
    return Fleet(entries=tuple(entries), reference_wheel_load_N=table.reference_wheel_load,
                 name=table.name or (Path(source).stem if source != "<fleet>" else "fleet"),
                 source=source, per=per)


def _check_size(table: dict[str, Any], source: str) -> None:
    """Refuse a fleet of more than :data:`MAX_FLEET_ENTRIES` types or
    :data:`MAX_FLEET_CASES` cases (payloads x speeds, all entries) before anything is
    validated or loaded: each case is a solve, each entry a vehicle file read."""
    entries = table.get("vehicle")
    if not isinstance(entries, list):
        return
    if len(entries) > MAX_FLEET_ENTRIES:
        raise VehicleError(
            f"{source}: fleet.vehicle: {len(entries)} entries; a fleet allows at most "
            f"{MAX_FLEET_ENTRIES} vehicle types (merge types, or split the fleet)"
        )
    total = 0
    for i, entry in enumerate(entries):
        if not isinstance(entry, dict):
            continue
        payloads = entry.get("payload", [1.0])
        speeds = entry.get("speed_kmh")
        n_payloads = len(payloads) if isinstance(payloads, list) else 1
        points = entry.get("speed_points", DEFAULT_SPEED_POINTS)
        n_speeds = len(speeds) if isinstance(speeds, list) else (
            points if isinstance(points, int) and "speed_std_kmh" in entry else 1)
        cases = n_payloads * max(n_speeds, 1)
        total += cases
        if cases > MAX_FLEET_CASES or total > MAX_FLEET_CASES:
            what = (f"fleet.vehicle[{i + 1}]: {n_payloads} payloads x {n_speeds} speeds = "
                    f"{cases} cases" if cases > MAX_FLEET_CASES
                    else f"fleet.vehicle: the entries up to [{i + 1}] make {total} cases")
            raise VehicleError(
                f"{source}: {what}; a fleet allows at most {MAX_FLEET_CASES} cases (payloads "
                "x speeds, all entries) in all, each one a solve"
            )


def _cases(e: _Entry) -> tuple[Case, ...]:
    total = float(e.count if e.count is not None else e.share)  # type: ignore[arg-type]
    pw = np.asarray(e.payload_weights or [1.0] * len(e.payload), dtype=float)
    pw = pw / pw.sum()
    if e.speed_kmh is not None:
        speeds = np.asarray(e.speed_kmh, dtype=float)
        sw = np.asarray(e.speed_weights or [1.0] * len(speeds), dtype=float)
        sw = sw / sw.sum()
    else:
        nodes, sw = _hermite(e.speed_points if e.speed_std_kmh else 1)
        speeds = float(e.speed_mean_kmh) + nodes * float(e.speed_std_kmh or 0.0)  # type: ignore[arg-type]
    return tuple(
        Case(payload_factor=float(p), speed_m_s=float(v) / 3.6, weight=total * float(a * b))
        for p, a in zip(e.payload, pw, strict=True)
        for v, b in zip(speeds, sw, strict=True)
        if a * b > 0
    )


def _load_vehicle(spec: str, base_dir: Path | None, where: str) -> tuple[Any, bool]:
    """The vehicle of `spec` (file relative to `base_dir`, or preset) and whether it is whole."""
    from pitchroll.vehicles.loading import load_whole_vehicle, preset_names
    from pitchroll.vehicles.two_contact import PRESETS, load_vehicle

    path = Path(spec)
    preset = spec in PRESETS or spec in preset_names()
    # a file relative to the fleet file's folder, never to wherever the command runs (a
    # vehicle.toml missing there was taken from the current folder: issue 21)
    if base_dir is not None and not path.is_absolute() and (
            os.path.lexists(base_dir / path) or not preset):
        path = base_dir / path
    try:
        # a FIFO, a device or a link to one is named as such (read_toml), not "no such file"
        if path.is_file() or (os.path.lexists(path) and not preset):
            raw = read_toml(path, "vehicle", VehicleError)
            table = raw.get("vehicle") if isinstance(raw, dict) else None
            if isinstance(table, dict) and ("axle" in table or "body" in table):
                return load_whole_vehicle(path), True
            return load_vehicle(path), False
        if spec in PRESETS:
            return load_vehicle(spec), False
        if spec in preset_names():
            return load_whole_vehicle(spec), True
        # a file name: "no such vehicle TOML file", named where it was looked for; else the
        # unknown preset, with the presets
        looks_like_file = Path(spec).suffix != "" or "/" in spec or os.sep in spec
        return load_vehicle(path if looks_like_file else spec), False
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        first = str(exc).splitlines()[0] if str(exc) else "not UTF-8"
        raise VehicleError(f"{where}.vehicle: {path}: not a valid TOML file ({first})") from None
    except OSError as exc:
        raise VehicleError(f"{where}.vehicle: {path}: {exc.strerror or exc}") from None
    except PitchrollError as exc:
        raise VehicleError(f"{where}.vehicle: {str(exc).splitlines()[0]}") from None


def load_fleet(path: str | Path) -> Fleet:
    """Read a fleet TOML file (see ``docs/fleets.md``; the contract is its first example).

    Raises
    ------
    VehicleError
        One line naming the file and the field.

    Examples
    --------
    The bundled example: each type's cases share out its passages per day, and the three
    Gauss-Hermite speeds of the tractor-semitrailer keep their mean, 82 km/h:

    >>> fleet = load_fleet(example_fleet_path())
    >>> [round(e.weight, 9) for e in fleet.entries], fleet.n_cases
    ([400.0, 150.0, 200.0, 60.0, 100.0], 15)
    >>> semi = fleet.entries[0]
    >>> round(sum(c.weight * c.speed_m_s for c in semi.cases) / semi.weight * 3.6, 9)
    82.0
    """
    if not os.fspath(path):  # Path("") is "." and would be called a folder
        raise VehicleError("the fleet file name is empty ('' given): name a fleet TOML file")
    p = Path(path)
    # regular file, size, encoding, nesting checked before parsing (a FIFO hung, /dev/zero
    # filled the memory, deep nesting overflowed the parser)
    data = read_toml(p, "fleet", VehicleError)
    return fleet_from_dict(data, str(p), p.parent)


def example_fleet_path(n_tracks: int = 2) -> Path:
    """The bundled example fleet: ``data/fleets/example.toml`` (whole 3-D vehicles and the seed
    axle, for two-track profiles) or, for one track, ``example-pitch.toml`` (pitch plane)."""
    from importlib import resources

    name = "example.toml" if n_tracks >= 2 else "example-pitch.toml"
    return Path(str(resources.files("pitchroll.data").joinpath(f"fleets/{name}")))


def single_vehicle_fleet(vehicle: Any, model: str, speed_m_s: float, *,
                         spacing_m: float | None = None, count: float = 1.0,
                         label: str | None = None) -> Fleet:
    """A fleet of one vehicle type at one speed and the legal load (for the library and tests).

    Examples
    --------
    >>> fleet = single_vehicle_fleet("seed-truck-axle", "axle", 80 / 3.6, count=250.0)
    >>> fleet.n_cases, fleet.entries[0].weight, fleet.entries[0].cases[0].payload_factor
    (1, 250.0, 1.0)
    """
    name = str(label or getattr(vehicle, "name", "vehicle"))
    return Fleet(entries=(FleetEntry(label=name, vehicle=vehicle, model=model,
                                     spacing_m=spacing_m,
                                     cases=(Case(1.0, float(speed_m_s), float(count)),)),))
