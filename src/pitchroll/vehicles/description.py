"""Whole vehicles described: the ``[vehicle]`` table, validated and checked as a whole.

The description (issue 10's vehicle file, a contract) is a ``[vehicle]`` table with
``[[vehicle.body]]``, ``[[vehicle.axle]]`` and optional ``[[vehicle.group]]`` tables,
SI units, ``x`` in metres behind the first axle (axle 1 at x = 0), ``y`` (a body's centre of
mass) in metres left of the vehicle's centre line. It is read by pydantic models that refuse
unknown keys (:class:`WholeVehicle`), then checked as a whole (:func:`check`); the description
is what every solver takes once assembled (:func:`pitchroll.vehicles.assembly.assemble`), and
the seed's two-contact models are constructors of it (:mod:`pitchroll.vehicles.seed_models`).
"""

from __future__ import annotations

import math
import unicodedata
from collections.abc import Sequence
from typing import Annotated, Any

import numpy as np
from numpy.typing import NDArray
from pydantic import (
    BaseModel,
    ConfigDict,
    PlainSerializer,
    PlainValidator,
    PrivateAttr,
    ValidationError,
)

from pitchroll.base.errors import VehicleError, unknown_key_message
from pitchroll.base.limits import MAX_AXLES, MAX_BODIES, MAX_VEHICLE_LENGTH_M, MIN_AXLE_SPACING_M
from pitchroll.vehicles.apt import AptDevice
from pitchroll.vehicles.tire import (
    DEFAULT_TIRE_PRESSURE_PA,
    MAX_DUAL_SPACING_M,
    MAX_FOOTPRINT_M,
    TIRE_PRESSURE_RANGE_PA,
)
from pitchroll.vehicles.two_contact import STANDARD_GRAVITY

Array = NDArray[np.float64]

#: Tolerance on "the same x" for supports and on a pitch-free body's x [m].
X_TOLERANCE_M = 1e-9

#: Plausible range of every numeric field of a whole vehicle, per table: (low, high, unit and
#: why). Per wheel side where a field is halved per side. As for the two-contact vehicle
#: (:data:`pitchroll.vehicles.two_contact.PLAUSIBLE_RANGES`): wide enough for a per-unit model
#: and for any road vehicle, narrow enough that a unit mistake (t for kg, N/mm for N/m) or a
#: number such as 1e-300 that would underflow the model's frequencies is refused instead of
#: printing NaN.
#: x and the hitch's x are bounded by :data:`pitchroll.base.limits.MAX_VEHICLE_LENGTH_M`, the tire
#: footprint by :data:`pitchroll.vehicles.tire.MAX_FOOTPRINT_M`.
PLAUSIBLE_RANGES: dict[str, dict[str, tuple[float, float, str]]] = {
    "vehicle": {
        "track_width": (0.1, 10.0, "m: wheel paths 0.1 m (a scale model) to 10 m (the "
                        "widest mining trucks) apart"),
        "tire_pressure": (*TIRE_PRESSURE_RANGE_PA, "Pa: a car tire run soft (0.1 MPa) to an "
                          "aircraft tire (2 MPa); kPa or bar for Pa is refused"),
    },
    "body": {
        "mass": (1e-3, 1e6, "kg: a per-unit model (1 kg) to a 1000 t body"),
        "pitch_inertia": (1e-6, 1e9, "kg m^2: up to a 1000 t body 100 m long"),
        "roll_inertia": (1e-6, 1e8, "kg m^2: up to a 1000 t body 10 m wide and high"),
    },
    "group": {
        "mass": (0.0, 1e5, "kg: a walking beam with its axles, up to 100 t"),
        "pitch_inertia": (0.0, 1e7, "kg m^2"),
        "suspension_stiffness": (1e-3, 1e10, "N/m"),
        "suspension_damping": (0.0, 1e9, "N s/m"),
    },
    "axle": {
        "unsprung_mass": (0.0, 1e5, "kg: 0 only on a group's axle, else at least 1e-4 kg"),
        "suspension_stiffness": (1e-3, 1e10, "N/m"),
        "suspension_damping": (0.0, 1e9, "N s/m"),
        "tire_stiffness": (1e-3, 1e10, "N/m"),
        "tire_damping": (0.0, 1e9, "N s/m"),
        "suspension_friction": (0.0, 1e6, "N: a leaf pack's friction limit, up to 1000 kN"),
        "friction_deflection": (1e-5, 0.1, "m: Fancher's beta, 0.01 mm to 100 mm"),
        "air_spring_height": (0.01, 2.0, "m: an air spring's gas height V / A"),
        "bump_stop_clearance": (1e-4, 0.5, "m: the stroke from static to the bump stop"),
        "bump_stop_stiffness": (1e-3, 1e10, "N/m"),
        "dual_spacing": (0.0, MAX_DUAL_SPACING_M, "m: dual tires centre to centre, 0 for a "
                         "single tire; twin tires run 0.3-0.4 m apart"),
    },

}
#: Smallest unsprung mass of a suspended wheel [kg]
#: (:data:`pitchroll.vehicles.two_contact.PLAUSIBLE_RANGES`).
MIN_UNSPRUNG_MASS_KG = 1e-4
#: Natural frequencies an assembled vehicle may have [Hz]: body modes of road vehicles lie at
#: 0.5-4 Hz and wheel hop at 8-20 Hz; outside 0.05-300 Hz (the bands of
#: :data:`pitchroll.vehicles.two_contact.PLAUSIBLE_FREQUENCY_HZ`) a mass, inertia or stiffness
#: is in the wrong unit, and the solvers' steps and bandwidths would be meaningless.
PLAUSIBLE_FREQUENCY_HZ = (0.05, 300.0)


# ------------------------------------------------------------------ value checks
def _reject_bool(value: Any) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"must be a number, got {value!r}")


def _number(minimum: float, strict: bool, upper: float = 1e12, why: str = "") -> Any:
    """A validator of one finite number >= (or >) `minimum` and at most `upper` (`why`: the
    unit and reason of the upper bound, for the message)."""
    sign = ">" if strict else ">="

    def check(value: Any) -> float:
        _reject_bool(value)
        try:
            x = float(value)
        except OverflowError:  # an integer beyond float's range
            x = math.inf
        if not math.isfinite(x):
            raise ValueError(f"must be a finite number, got {value!r}")
        if x < minimum or (strict and x == minimum):
            raise ValueError(f"must be {sign} {minimum:g}, got {value!r}")
        if x > upper:
            raise ValueError(f"must be at most {upper:g}{why}, got {value!r}")
        return x

    return check


def _sided(minimum: float, strict: bool, upper: float = 1e12) -> Any:
    """A validator of a whole-axle number or a [left, right] pair of numbers."""
    one = _number(minimum, strict, upper)

    def check(value: Any) -> float | tuple[float, float]:
        if isinstance(value, (list, tuple)):
            if len(value) != 2:
                raise ValueError(
                    f"must be one number or a [left, right] pair, got a list of {len(value)}"
                )
            return (one(value[0]), one(value[1]))
        return one(value)

    return check


#: Longest name of a vehicle, body or group [characters].
MAX_NAME_CHARS = 200
#: Unicode categories refused in names: control and format characters (newlines, tabs,
#: bidirectional overrides such as U+202E, zero-width joiners), surrogates, line and
#: paragraph separators; they would break the one-line messages, tables and CSV headers.
_BAD_NAME_CATEGORIES = frozenset({"Cc", "Cf", "Cs", "Zl", "Zp"})


def _name(value: Any) -> str:
    if not isinstance(value, str) or not value.strip():
        raise ValueError(f"must be a non-empty string, got {value!r}")
    if len(value) > MAX_NAME_CHARS:
        raise ValueError(f"must be at most {MAX_NAME_CHARS} characters, got {len(value)}")
    bad = next((c for c in value if unicodedata.category(c) in _BAD_NAME_CATEGORIES), None)
    if bad is not None:
        raise ValueError(
            f"must be printable text without control or format characters, got {bad!r} "
            f"(U+{ord(bad):04X}) in {value[:40]!r}"
        )
    return value


def _wheel_paths(value: Any) -> int:
    if type(value) is not int or value not in (1, 2):
        raise ValueError(f"must be the integer 1 (pitch plane) or 2 (pitch and roll), got "
                         f"{value!r}")
    return int(value)


Positive = Annotated[float, PlainValidator(_number(0.0, True))]
NonNegative = Annotated[float, PlainValidator(_number(0.0, False))]
Distance = Annotated[float, PlainValidator(_number(
    0.0, False, MAX_VEHICLE_LENGTH_M, " m (x is measured behind axle 1; no road vehicle is "
    "that long)"))]


def _lateral(value: Any) -> float:
    _reject_bool(value)
    y = float(value)
    if not math.isfinite(y) or abs(y) > MAX_LATERAL_M:
        raise ValueError(f"must be a lateral offset in [-{MAX_LATERAL_M:g}, {MAX_LATERAL_M:g}] m "
                         f"(left of the centre line positive), got {value!r}")
    return y


#: Largest lateral offset of a body's centre of mass [m] (half the widest track width).
MAX_LATERAL_M = 5.0
Lateral = Annotated[float, PlainValidator(_lateral)]
Sided = float | tuple[float, float]


def _plain_sided(value: Any) -> Any:
    """A whole-axle number as a float, a [left, right] pair as a list (the TOML's form)."""
    if isinstance(value, (list, tuple)):
        return [float(v) for v in value]
    return float(value)


_SIDED_OUT = PlainSerializer(_plain_sided, return_type=Any)
PositiveSided = Annotated[Sided, PlainValidator(_sided(0.0, True)), _SIDED_OUT]
NonNegativeSided = Annotated[Sided, PlainValidator(_sided(0.0, False)), _SIDED_OUT]
FootprintSided = Annotated[Sided, PlainValidator(_sided(0.0, False, MAX_FOOTPRINT_M)),
                           _SIDED_OUT]
Name = Annotated[str, PlainValidator(_name)]


class _Table(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Hitch(_Table):
    """A fifth wheel: the body's point at x [m] moves vertically with `body`'s point at x."""

    body: Name
    x: Distance


class Body(_Table):
    """A rigid sprung body: mass [kg], inertias about its centre of mass [kg m^2], x [m]
    behind axle 1 and y [m] left of the centre line (of its centre of mass; y only with
    ``wheel_paths = 2``: a load off the centre line, as the seed's axle model's alpha)."""

    name: Name
    mass: Positive
    x: Distance
    y: Lateral = 0.0
    pitch_inertia: Positive | None = None
    roll_inertia: Positive | None = None
    hitch: Hitch | None = None


class Group(_Table):
    """A load-sharing group (walking beam): hung at x [m] from `body` by its suspension
    [N/m, N s/m]; mass [kg] and pitch inertia [kg m^2] of the beam(s), halved per side
    when ``wheel_paths = 2``."""

    name: Name
    body: Name
    x: Distance
    mass: NonNegative = 0.0
    pitch_inertia: NonNegative = 0.0
    suspension_stiffness: PositiveSided
    suspension_damping: NonNegativeSided


class Axle(_Table):
    """One axle: whole-axle values (halved per side when ``wheel_paths = 2``) or
    [left, right] pairs. Masses [kg], stiffnesses [N/m], damping [N s/m], x and the tire
    footprint [m]. An axle of a group may leave out its suspension (it rides on the beam).
    ``dual_spacing`` [m]: centre-to-centre spacing of each side's dual tires, 0 for a single
    tire (the wheel's load shared by the pair; it acts on the pavement's response only,
    :mod:`pitchroll.pavement.contacts`)."""

    body: Name
    x: Distance
    unsprung_mass: NonNegativeSided | None = None
    suspension_stiffness: PositiveSided | None = None
    suspension_damping: NonNegativeSided | None = None
    tire_stiffness: PositiveSided
    tire_damping: NonNegativeSided
    tire_footprint: FootprintSided | None = None
    # suspensions as they are built (pitchroll.vehicles.suspension; solved by the nonlinear
    # solver): leaf friction limit [N] and Fancher's beta [m], air spring gas height [m],
    # bump stop clearance [m] and stiffness [N/m]
    suspension_friction: NonNegativeSided | None = None
    friction_deflection: Positive | None = None
    air_spring_height: Positive | None = None
    bump_stop_clearance: Positive | None = None
    bump_stop_stiffness: PositiveSided | None = None
    dual_spacing: NonNegative = 0.0


class WholeVehicle(_Table):
    """A whole vehicle's description (the ``[vehicle]`` table of issue 10's file format).

    ``tire_pressure`` [Pa] is every tire's inflation pressure (default 0.7 MPa): a tire's
    contact area follows its load at it in the pavement's response
    (:mod:`pitchroll.pavement.contacts`); the dynamics do not depend on it."""

    name: Name = "vehicle"
    wheel_paths: Annotated[int, PlainValidator(_wheel_paths)]
    track_width: Positive | None = None
    tire_pressure: Positive = DEFAULT_TIRE_PRESSURE_PA
    body: list[Body]
    axle: list[Axle]
    group: list[Group] = []
    #: an accelerated pavement testing machine's published speeds and loads
    #: (:mod:`pitchroll.vehicles.apt`), or None for a road vehicle
    apt: AptDevice | None = None
    _source: str = PrivateAttr(default="vehicle")

    @property
    def source(self) -> str:
        """Where the description came from (its file or preset), for messages."""
        return self._source

    def to_dict(self) -> dict[str, Any]:
        """The description as plain JSON-ready values (the TOML's structure)."""
        return self.model_dump(mode="json", exclude_none=True)

    @property
    def n_wheels(self) -> int:
        """Wheels (contacts): one per axle, or two with ``wheel_paths = 2``."""
        return len(self.axle) * self.wheel_paths

    @property
    def weight_N(self) -> float:
        """Total weight [N] (bodies, groups and unsprung masses).

        Examples
        --------
        >>> from pitchroll.vehicles.loading import load_whole_vehicle
        >>> bus = load_whole_vehicle("city-bus")
        >>> masses = sum(b.mass for b in bus.body) + sum(g.mass for g in bus.group)
        >>> unsprung = sum(sum(a.unsprung_mass) if isinstance(a.unsprung_mass, tuple)
        ...                else a.unsprung_mass for a in bus.axle)
        >>> bool(np.isclose(bus.weight_N, (masses + unsprung) * 9.80665))
        True
        """
        mass = sum(b.mass for b in self.body) + sum(g.mass for g in self.group)
        for a in self.axle:
            m = a.unsprung_mass or 0.0
            mass += sum(m) if isinstance(m, tuple) else m
        return mass * STANDARD_GRAVITY

    def with_values(self, changes: dict[str, Any]) -> WholeVehicle:
        """A copy with fields changed, validated again. Keys are ``table.N.field`` with N
        counting from 1 (``axle.3.suspension_stiffness``, ``body.2.mass``) or a top-level
        field (``track_width``).

        Examples
        --------
        >>> from pitchroll.vehicles.loading import load_whole_vehicle
        >>> bus = load_whole_vehicle("city-bus")
        >>> heavier = bus.with_values({"body.1.mass": 2 * bus.body[0].mass})
        >>> bool(np.isclose(heavier.weight_N - bus.weight_N, bus.body[0].mass * 9.80665))
        True
        """
        data = self.model_dump(mode="python")
        for key, value in changes.items():
            parts = key.split(".")
            if len(parts) == 1 and parts[0] in ("name", "wheel_paths", "track_width",
                                                "tire_pressure", "apt"):
                data[parts[0]] = value
                continue
            if len(parts) != 3 or parts[0] not in ("body", "axle", "group"):
                raise VehicleError(
                    f"vehicle: cannot set {key!r}; use body.N.field, axle.N.field, "
                    "group.N.field, track_width or tire_pressure"
                )
            table, index, name = parts
            rows = data[table]
            plain = index.isascii() and index.isdigit()  # not '１' nor '²': ASCII digits
            if not plain or not 1 <= int(index) <= len(rows):
                shown = index if plain else repr(index)
                raise VehicleError(
                    f"vehicle: {key!r}: there is no {table} {shown} (1-{len(rows)})"
                )
            rows[int(index) - 1][name] = value
        if data["wheel_paths"] == 1 and self.wheel_paths == 2:
            # the pitch-plane copy of a 3-D vehicle: its roll-only fields are dropped
            if "track_width" not in changes:
                data["track_width"] = None
            for row in data["body"]:
                row["roll_inertia"] = None
        return parse(data, "vehicle")


# ------------------------------------------------------------------ parsing
_TABLE_NAMES = {"body": "body", "axle": "axle", "group": "group"}


def _error_line(exc: ValidationError, where: str, data: Any) -> str:
    errors = exc.errors()
    # an unknown key first: a misspelt key is also a missing one, and its name is the clue
    err = next((e for e in errors if e["type"] == "extra_forbidden"), errors[0])
    loc = [str(p) for p in err["loc"]]
    kind = err["type"]
    place = "[vehicle]"
    field_name = ""
    if loc and loc[0] in _TABLE_NAMES and len(loc) >= 2 and loc[1].isdigit():
        place = f"{loc[0]} {int(loc[1]) + 1}"
        rest = loc[2:]
    else:
        rest = loc
    if rest:
        field_name = ".".join(rest)
    if kind == "extra_forbidden":
        tables: dict[str, type[BaseModel]] = {"body": Body, "axle": Axle, "group": Group}
        model: type[BaseModel] = WholeVehicle
        if rest and rest[0] == "apt":
            model = AptDevice
            place = "[vehicle.apt]"
        elif place != "[vehicle]":
            model = tables[loc[0]]
            if len(rest) > 1 and rest[0] == "hitch":
                model = Hitch
        return unknown_key_message(f"{where}: {place}", rest[-1], model.model_fields)
    if rest and rest[0] == "apt" and len(rest) > 1:
        place, field_name = "[vehicle.apt]", ".".join(rest[1:])
    if kind == "missing":
        return f"{where}: {place}: missing key '{field_name}'"
    msg = str(err["msg"]).removeprefix("Value error, ")
    if kind in ("list_type", "model_type", "dict_type"):
        msg = f"must be a {'list of tables' if kind == 'list_type' else 'table'}"
    return f"{where}: {place}: field '{field_name}' {msg}".rstrip()


def parse(data: Any, where: str) -> WholeVehicle:
    """Validate a ``[vehicle]`` table (a dict) into a checked :class:`WholeVehicle`.

    Raises
    ------
    VehicleError
        One line naming `where` (the file), the table and field, the value, what is allowed.
    """
    if not isinstance(data, dict):
        raise VehicleError(f"{where}: [vehicle] must be a table")
    try:
        desc = WholeVehicle.model_validate(data)
    except ValidationError as exc:
        raise VehicleError(_error_line(exc, where, data)) from None
    check(desc, where)
    desc._source = where
    return desc


def _has_pair(value: Any) -> bool:
    return isinstance(value, tuple)


def _supports(desc: WholeVehicle) -> tuple[dict[str, list[float]], dict[str, list[float]]]:
    """x of the supports of every body (axles, groups, its own hitch) and group (axles)."""
    bodies: dict[str, list[float]] = {b.name: [] for b in desc.body}
    groups: dict[str, list[float]] = {g.name: [] for g in desc.group}
    for a in desc.axle:
        (bodies if a.body in bodies else groups)[a.body].append(a.x)
    for g in desc.group:
        bodies[g.body].append(g.x)
    return bodies, groups


def _distinct(xs: list[float]) -> list[float]:
    out: list[float] = []
    for x in sorted(xs):
        if not out or x - out[-1] > X_TOLERANCE_M:
            out.append(x)
    return out


def check(desc: WholeVehicle, where: str) -> None:
    """The checks across tables (references, order, supports); one-line VehicleError."""
    paths = desc.wheel_paths
    if paths == 2 and desc.track_width is None:
        raise VehicleError(f"{where}: [vehicle]: wheel_paths = 2 needs 'track_width' [m]")
    counts = (("body", len(desc.body), MAX_BODIES), ("group", len(desc.group), MAX_BODIES),
              ("axle", len(desc.axle), MAX_AXLES))
    for table_name, count, limit in counts:
        if count > limit:
            raise VehicleError(
                f"{where}: [vehicle]: {count} [[vehicle.{table_name}]] tables; at most {limit}"
            )
    if paths == 1:
        if desc.track_width is not None:
            raise VehicleError(
                f"{where}: [vehicle]: 'track_width' applies to wheel_paths = 2 only (a "
                "pitch-plane vehicle has one wheel path); remove it or set wheel_paths = 2"
            )
        for i, b in enumerate(desc.body):
            if b.y != 0.0:
                raise VehicleError(
                    f"{where}: body {i + 1} ('{b.name}'): 'y' applies to wheel_paths = 2 only "
                    "(a pitch-plane vehicle has its loads on its one wheel path); remove it"
                )
            if b.roll_inertia is not None:
                raise VehicleError(
                    f"{where}: body {i + 1} ('{b.name}'): 'roll_inertia' applies to "
                    "wheel_paths = 2 only (a pitch-plane vehicle does not roll); remove it"
                )
    _check_ranges(desc, where)
    if desc.apt is not None and desc.apt.problem() is not None:
        raise VehicleError(f"{where}: [vehicle.apt]: {desc.apt.problem()}")
    if not desc.body:
        raise VehicleError(f"{where}: [vehicle]: at least one [[vehicle.body]] is needed")
    if not desc.axle:
        raise VehicleError(f"{where}: [vehicle]: at least one [[vehicle.axle]] is needed")
    names: set[str] = set()
    named: tuple[tuple[str, Sequence[Body | Group]], ...] = (("body", desc.body),
                                                             ("group", desc.group))
    for kind, items in named:
        for i, item in enumerate(items):
            if item.name in names:
                raise VehicleError(
                    f"{where}: {kind} {i + 1}: name '{item.name}' is used twice (bodies and "
                    "groups need distinct names)"
                )
            names.add(item.name)
    body_names = [b.name for b in desc.body]
    group_names = [g.name for g in desc.group]
    for i, b in enumerate(desc.body):
        if paths == 2 and b.roll_inertia is None:
            raise VehicleError(
                f"{where}: body {i + 1} ('{b.name}'): wheel_paths = 2 needs 'roll_inertia' "
                "[kg m^2]"
            )
        if paths == 2 and desc.track_width is not None and abs(b.y) >= desc.track_width / 2:
            raise VehicleError(
                f"{where}: body {i + 1} ('{b.name}'): y = {b.y:g} m lies outside the wheel "
                f"paths (|y| < track_width / 2 = {desc.track_width / 2:g} m)"
            )
        if b.hitch is not None:
            if b.hitch.body not in body_names:
                raise VehicleError(
                    f"{where}: body {i + 1} ('{b.name}'): hitch body '{b.hitch.body}' does "
                    f"not exist; bodies: {', '.join(body_names)}"
                )
            if b.hitch.body == b.name:
                raise VehicleError(
                    f"{where}: body {i + 1} ('{b.name}'): a body cannot be hitched to itself"
                )
    # hitch cycles: follow each chain of hitches
    parent = {b.name: b.hitch.body for b in desc.body if b.hitch is not None}
    for start in parent:
        seen = [start]
        node = start
        while node in parent:
            node = parent[node]
            if node in seen:
                chain = " -> ".join([*seen, node])
                raise VehicleError(f"{where}: hitch cycle {chain}: a chain of hitches must end "
                                   "at a body that is not hitched")
            seen.append(node)
    for i, g in enumerate(desc.group):
        if g.body not in body_names:
            raise VehicleError(
                f"{where}: group {i + 1} ('{g.name}'): body '{g.body}' does not exist; "
                f"bodies: {', '.join(body_names)}"
            )
    previous = -math.inf
    for i, a in enumerate(desc.axle):
        where_a = f"{where}: axle {i + 1}"
        if a.body not in body_names and a.body not in group_names:
            raise VehicleError(
                f"{where_a}: body '{a.body}' does not exist; bodies and groups: "
                f"{', '.join(body_names + group_names)}"
            )
        if i == 0 and a.x != 0.0:
            raise VehicleError(
                f"{where_a}: x = {a.x:g} m; x is measured behind the first axle, so axle 1 "
                "must be at x = 0"
            )
        if a.x <= previous:
            raise VehicleError(
                f"{where_a}: x = {a.x:g} m is not behind axle {i} (x = {previous:g} m); list "
                "the axles front to rear"
            )
        if a.x - previous < MIN_AXLE_SPACING_M:
            raise VehicleError(
                f"{where_a}: x = {a.x:g} m is only {a.x - previous:.3g} m behind axle {i} "
                f"(x = {previous:g} m); axles lie at least {MIN_AXLE_SPACING_M:g} m apart "
                "(closer, their wheels would overlap)"
            )
        previous = a.x
        has_k = a.suspension_stiffness is not None
        has_c = a.suspension_damping is not None
        if has_k != has_c:
            raise VehicleError(
                f"{where_a}: give both 'suspension_stiffness' and 'suspension_damping', or "
                "neither (an axle of a group riding on its beam)"
            )
        if not has_k and a.body not in group_names:
            raise VehicleError(
                f"{where_a}: missing key 'suspension_stiffness' (only an axle of a group may "
                "leave out its suspension)"
            )
        if has_k:
            m = a.unsprung_mass
            if m is None:
                raise VehicleError(f"{where_a}: missing key 'unsprung_mass'")
            smallest = min(m) if isinstance(m, tuple) else m
            if smallest <= 0:
                raise VehicleError(
                    f"{where_a}: field 'unsprung_mass' must be > 0 on a suspended axle, "
                    f"got {m!r}"
                )
        _check_elements(a, where_a, has_k)
        if paths == 1:
            for key in ("unsprung_mass", "suspension_stiffness", "suspension_damping",
                        "tire_stiffness", "tire_damping", "tire_footprint",
                        "suspension_friction", "bump_stop_stiffness"):
                if _has_pair(getattr(a, key)):
                    raise VehicleError(
                        f"{where_a}: field '{key}' is a [left, right] pair, but wheel_paths = "
                        "1 (pitch plane) takes the whole-axle value"
                    )
    if paths == 1:
        for i, g in enumerate(desc.group):
            for key in ("suspension_stiffness", "suspension_damping"):
                if _has_pair(getattr(g, key)):
                    raise VehicleError(
                        f"{where}: group {i + 1}: field '{key}' is a [left, right] pair, but "
                        "wheel_paths = 1 (pitch plane) takes the whole value"
                    )
    body_x, group_x = _supports(desc)
    for kind, items in named:
        table = body_x if kind == "body" else group_x
        for i, item in enumerate(items):
            xs = list(table[item.name])
            if not xs:
                raise VehicleError(
                    f"{where}: {kind} {i + 1} ('{item.name}') has no axle"
                    f"{' or group' if kind == 'body' else ''} under it (a singular model)"
                )
            hitch = getattr(item, "hitch", None)
            if hitch is not None:
                xs.append(hitch.x)
            distinct = _distinct(xs)
            if len(distinct) == 1 and abs(item.x - distinct[0]) > X_TOLERANCE_M:
                raise VehicleError(
                    f"{where}: {kind} {i + 1} ('{item.name}') rests only on supports at x = "
                    f"{distinct[0]:g} m, so it has no pitch and its x ({item.x:g} m) must "
                    "equal that x (a singular model)"
                )
            if isinstance(item, Body) and len(distinct) > 1 and item.pitch_inertia is None:
                raise VehicleError(
                    f"{where}: body {i + 1} ('{item.name}'): missing key 'pitch_inertia' "
                    "[kg m^2] (its supports lie at more than one x)"
                )


def _check_ranges(desc: WholeVehicle, where: str) -> None:
    """Every numeric field inside :data:`PLAUSIBLE_RANGES` (one-line VehicleError)."""
    tables: tuple[tuple[str, Sequence[BaseModel]], ...] = (
        ("vehicle", [desc]), ("body", desc.body), ("group", desc.group), ("axle", desc.axle))
    for kind, items in tables:
        for i, item in enumerate(items):
            place = "[vehicle]" if kind == "vehicle" else f"{kind} {i + 1}"
            for key, (low, high, why) in PLAUSIBLE_RANGES[kind].items():
                value = getattr(item, key)
                if value is None:
                    continue
                for x in value if isinstance(value, tuple) else (value,):
                    small = key == "unsprung_mass" and 0.0 < x < MIN_UNSPRUNG_MASS_KG
                    if small or not low <= x <= high:
                        raise VehicleError(
                            f"{where}: {place}: field '{key}' = {x!r} is outside its "
                            f"plausible range [{low:g}, {high:g}] {why}"
                        )


def _check_elements(a: Axle, where_a: str, suspended: bool) -> None:
    """The nonlinear suspension fields (:mod:`pitchroll.vehicles.suspension`) come with
    their partners and only on an axle with its own suspension."""
    given = [k for k in ("suspension_friction", "friction_deflection", "air_spring_height",
                         "bump_stop_clearance", "bump_stop_stiffness")
             if getattr(a, k) is not None]
    if given and not suspended:
        raise VehicleError(f"{where_a}: field '{given[0]}' needs the axle's own suspension "
                           "(an axle riding on its group's beam has none)")
    if (a.suspension_friction is not None) != (a.friction_deflection is not None):
        raise VehicleError(
            f"{where_a}: give both 'suspension_friction' [N] and 'friction_deflection' [m] "
            "(Fancher's beta: the deflection over which the friction builds up), or neither")
    if (a.bump_stop_clearance is not None) != (a.bump_stop_stiffness is not None):
        raise VehicleError(
            f"{where_a}: give both 'bump_stop_clearance' [m] and 'bump_stop_stiffness' "
            "[N/m], or neither")
    if (a.air_spring_height is not None and a.bump_stop_clearance is not None
            and a.bump_stop_clearance >= 0.9 * a.air_spring_height):
        raise VehicleError(
            f"{where_a}: 'bump_stop_clearance' = {a.bump_stop_clearance:g} m must be less "
            f"than 0.9 'air_spring_height' ({0.9 * a.air_spring_height:g} m): the stop acts "
            "before the bellows is empty")
