"""The pavement structure: layers of linear elastic material on a half-space (a TOML file).

A structure file lists ``[[pavement.layer]]`` tables from the surface down (``docs/pavement-
response.md``)::

    [pavement]
    name = "my road"            # optional
    source = "where it is from" # optional
    [[pavement.layer]]
    name = "asphalt"            # optional
    thickness = 0.15            # m; omitted for the last layer, a half-space
    modulus = 3.0e9             # Pa
    poisson = 0.30
    interface = "bonded"        # the interface below this layer: "bonded" (default) or
                                # "frictionless"
    air_voids = 5.0             # optional, asphalt layers: air voids V_a [% by volume]
    binder_volume = 11.0        # optional, asphalt layers: effective binder V_b [% by volume]
    [[pavement.layer]]
    thickness = 0.60
    modulus = 2.0e8
    poisson = 0.35
    [[pavement.layer]]
    modulus = 4.0e7
    poisson = 0.40

The last layer is a half-space: it has no thickness and no interface below it; a single layer
is a homogeneous half-space. :func:`load_structure` reads a file or a preset (the TOML files in
``pitchroll/data/structures/``, each citing its source) into a frozen :class:`Structure` in SI
units. Bad input is answered here, once, by a :class:`~pitchroll.base.errors.StructureError`
of one line naming the file, the layer and the field, the value and what is allowed.

``air_voids`` and ``binder_volume`` are the mix volumetrics the asphalt transfer functions use
(the Asphalt Institute's mix factor C = 10^M, M = 4.84 (V_b / (V_a + V_b) - 0.69)); left out,
a layer's :meth:`Layer.volumetrics` gives the Asphalt Institute's standard mix,
:data:`DEFAULT_AIR_VOIDS_PERCENT` = 5 % and :data:`DEFAULT_BINDER_VOLUME_PERCENT` = 11 %
(MS-1, 1982; Huang 2004, section 7.3), for which C is close to 1. They do not enter the
elastic response.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import BaseModel, ConfigDict, ValidationError, field_validator, model_validator

from pitchroll.base.errors import StructureError, closest_key, unknown_key_message
from pitchroll.base.files import read_toml

FArray = NDArray[np.float64]
Interface = Literal["bonded", "frictionless"]

#: Interfaces a layer may have below it.
INTERFACES: tuple[str, ...] = ("bonded", "frictionless")
#: Air voids V_a of the Asphalt Institute's standard mix [% by volume] (MS-1; Huang 2004, 7.3).
DEFAULT_AIR_VOIDS_PERCENT = 5.0
#: Effective binder volume V_b of the Asphalt Institute's standard mix [% by volume].
DEFAULT_BINDER_VOLUME_PERCENT = 11.0
#: Most layers a structure may have (the response solves 4 n - 2 equations per wavenumber).
MAX_LAYERS = 20
#: Range of a layer's Young's modulus [Pa]: 0.1 MPa (softer than any soil) to 1000 GPa
#: (stiffer than steel); outside it the layered solution loses its digits (a modulus of
#: 1e-300 Pa gives infinite strains).
MODULUS_RANGE_PA = (1.0e5, 1.0e12)
#: Range of a layer's thickness [m]: 1 mm (a surface dressing) to 100 m.
THICKNESS_RANGE_M = (1.0e-3, 100.0)
#: Folder of the bundled structure presets (package data).
PRESET_FOLDER = "structures"


class _Layer(BaseModel):
    """One ``[[pavement.layer]]`` table, as in the file (SI units)."""

    model_config = ConfigDict(strict=True, extra="forbid", frozen=True)

    name: str | None = None
    thickness: float | None = None
    modulus: float
    poisson: float
    interface: str | None = None
    air_voids: float | None = None
    binder_volume: float | None = None

    @field_validator("thickness", "modulus", "poisson", "air_voids", "binder_volume",
                     mode="before")
    @classmethod
    def _number(cls, value: Any) -> Any:
        if isinstance(value, bool):
            raise ValueError("must be a number (not true or false)")
        if isinstance(value, int):
            return float(value)
        return value

    @field_validator("thickness")
    @classmethod
    def _thickness(cls, value: float | None) -> float | None:
        if value is not None and not (math.isfinite(value) and value > 0):
            raise ValueError("must be a finite number > 0 (m)")
        return value

    @field_validator("modulus")
    @classmethod
    def _modulus(cls, value: float) -> float:
        if not (math.isfinite(value) and value > 0):
            raise ValueError("must be a finite number > 0 (Pa)")
        return value

    @field_validator("poisson")
    @classmethod
    def _poisson(cls, value: float) -> float:
        if not (math.isfinite(value) and 0 < value < 0.5):
            raise ValueError("must lie in (0, 0.5)")
        return value

    @field_validator("interface")
    @classmethod
    def _interface(cls, value: str | None) -> str | None:
        if value is not None and value not in INTERFACES:
            raise ValueError('must be "bonded" or "frictionless"')
        return value

    @field_validator("air_voids", "binder_volume")
    @classmethod
    def _percent(cls, value: float | None) -> float | None:
        if value is not None and not (math.isfinite(value) and 0 < value < 100):
            raise ValueError("must be a percentage by volume in (0, 100)")
        return value

    @model_validator(mode="after")
    def _volumes(self) -> _Layer:
        va = DEFAULT_AIR_VOIDS_PERCENT if self.air_voids is None else self.air_voids
        vb = DEFAULT_BINDER_VOLUME_PERCENT if self.binder_volume is None else self.binder_volume
        if (self.air_voids is not None or self.binder_volume is not None) and va + vb >= 100:
            raise ValueError(f"binder_volume: air voids {va:g} % and binder {vb:g} % by volume "
                             "leave no room for the aggregate (their sum must be < 100)")
        return self


class _Pavement(BaseModel):
    model_config = ConfigDict(strict=True, extra="forbid", frozen=True)

    name: str | None = None
    source: str | None = None
    layer: tuple[_Layer, ...] = ()

    @field_validator("layer", mode="before")
    @classmethod
    def _tuple(cls, value: Any) -> Any:
        return tuple(value) if isinstance(value, list) else value


@dataclass(frozen=True)
class Layer:
    """One layer of a :class:`Structure`, in SI units.

    Attributes
    ----------
    name : str
        The file's ``name`` or ``layer N``.
    thickness_m : float or None
        [m]; None for the last layer (a half-space).
    modulus_Pa : float
        Young's modulus E [Pa].
    poisson : float
        Poisson's ratio nu [-], in (0, 0.5).
    interface : str or None
        The interface below the layer, ``"bonded"`` or ``"frictionless"``; None for the last.
    air_voids_percent, binder_volume_percent : float or None
        Mix volumetrics V_a, V_b [% by volume] as the file gives them (None: not given).
    """

    name: str
    thickness_m: float | None
    modulus_Pa: float
    poisson: float
    interface: str | None
    air_voids_percent: float | None = None
    binder_volume_percent: float | None = None

    @property
    def shear_modulus_Pa(self) -> float:
        """G = E / (2 (1 + nu)) [Pa].

        Examples
        --------
        >>> round(Layer("asphalt", 0.1, 2.6e9, 0.3, "bonded").shear_modulus_Pa, 3)
        1000000000.0
        """
        return self.modulus_Pa / (2.0 * (1.0 + self.poisson))

    def volumetrics(self) -> tuple[float, float]:
        """(V_a, V_b) [% by volume]: the file's values, or the Asphalt Institute's standard
        mix (:data:`DEFAULT_AIR_VOIDS_PERCENT`, :data:`DEFAULT_BINDER_VOLUME_PERCENT`).

        Examples
        --------
        >>> Layer("asphalt", 0.1, 3e9, 0.3, "bonded").volumetrics()
        (5.0, 11.0)
        """
        va = DEFAULT_AIR_VOIDS_PERCENT if self.air_voids_percent is None else self.air_voids_percent
        vb = (DEFAULT_BINDER_VOLUME_PERCENT if self.binder_volume_percent is None
              else self.binder_volume_percent)
        return float(va), float(vb)


@dataclass(frozen=True)
class Structure:
    """A validated pavement structure: layers from the surface down, the last a half-space.

    Attributes
    ----------
    layers : tuple of Layer
    name : str
    source : str
        The file or preset it was read from (``<structure>`` if built in code).
    reference : str or None
        The file's ``source`` (where the structure is from), if given.

    Examples
    --------
    The medium preset: 150 mm of asphalt on 600 mm of base on the subgrade; a point on an
    interface belongs to the layer above:

    >>> medium = load_structure("medium")
    >>> medium.n_layers, medium.interface_depths_m.tolist(), medium.bonded
    (3, [0.15, 0.75], (True, True))
    >>> medium.layer_of([0.0, 0.15, 0.16, 10.0]).tolist()
    [1, 1, 2, 3]
    """

    layers: tuple[Layer, ...]
    name: str = "structure"
    source: str = "<structure>"
    reference: str | None = None

    def __post_init__(self) -> None:
        check_layers(self.layers, self.source)

    @property
    def n_layers(self) -> int:
        """Number of layers, the half-space included."""
        return len(self.layers)

    @property
    def thicknesses_m(self) -> FArray:
        """Thicknesses of the layers above the half-space [m] (n - 1 values)."""
        return np.array([la.thickness_m for la in self.layers[:-1]], dtype=float)

    @property
    def interface_depths_m(self) -> FArray:
        """Depths of the interfaces below the surface [m] (n - 1 values, increasing)."""
        return np.cumsum(self.thicknesses_m)

    @property
    def moduli_Pa(self) -> FArray:
        """Young's moduli E [Pa], one per layer."""
        return np.array([la.modulus_Pa for la in self.layers], dtype=float)

    @property
    def poissons(self) -> FArray:
        """Poisson's ratios nu [-], one per layer."""
        return np.array([la.poisson for la in self.layers], dtype=float)

    @property
    def bonded(self) -> tuple[bool, ...]:
        """Whether each interface (n - 1, from the top) is bonded (else frictionless)."""
        return tuple(la.interface == "bonded" for la in self.layers[:-1])

    def layer_of(self, z_m: FArray | float) -> NDArray[np.int64]:
        """The layer (1-based) each depth `z_m` [m] lies in; a depth exactly on an interface
        belongs to the layer above (the bottom-of-asphalt convention)."""
        z = np.asarray(z_m, dtype=float)
        return np.searchsorted(self.interface_depths_m, z, side="left").astype(np.int64) + 1

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready description (SI units, the file's keys)."""
        return {
            "name": self.name,
            "source": self.source,
            "reference": self.reference,
            "layers": [
                {"name": la.name, "thickness": la.thickness_m, "modulus": la.modulus_Pa,
                 "poisson": la.poisson, "interface": la.interface,
                 "air_voids": la.air_voids_percent, "binder_volume": la.binder_volume_percent}
                for la in self.layers
            ],
            "units": {"thickness": "m", "modulus": "Pa", "poisson": "-", "air_voids": "%",
                      "binder_volume": "%"},
        }


def check_layers(layers: tuple[Layer, ...], where: str = "<structure>") -> None:
    """Refuse a layer sequence that is not a structure (the rules of the file, for layers
    built in code): at least one layer, a thickness on every layer but the last, none on the
    last, E finite > 0, nu in (0, 0.5), a known interface below every layer but the last.

    Raises
    ------
    StructureError
        One line naming `where` and the layer.
    """
    if not layers:
        raise StructureError(f"{where}: pavement.layer: no layer; give at least one "
                             "[[pavement.layer]] (a single one is a half-space)")
    if len(layers) > MAX_LAYERS:
        raise StructureError(f"{where}: pavement.layer: {len(layers)} layers, at most "
                             f"{MAX_LAYERS} are allowed")
    last = len(layers) - 1
    for i, la in enumerate(layers):
        at = f"{where}: pavement.layer[{i + 1}]"
        h = la.thickness_m
        if i == last and h is not None:
            raise StructureError(f"{at}.thickness: the last layer is a half-space and has no "
                                 f"thickness, got {h!r}; remove it (or add a layer below)")
        if i < last and h is None:
            raise StructureError(f"{at}.thickness: missing; every layer but the last (the "
                                 "half-space) needs a thickness in m")
        if h is not None and not (math.isfinite(h) and h > 0):
            raise StructureError(f"{at}.thickness: must be a finite number > 0 (m), got {h!r}")
        if h is not None and not THICKNESS_RANGE_M[0] <= h <= THICKNESS_RANGE_M[1]:
            raise StructureError(f"{at}.thickness: must lie in [{THICKNESS_RANGE_M[0]:g}, "
                                 f"{THICKNESS_RANGE_M[1]:g}] m, got {h!r}")
        if not (math.isfinite(la.modulus_Pa) and la.modulus_Pa > 0):
            raise StructureError(f"{at}.modulus: must be a finite number > 0 (Pa), "
                                 f"got {la.modulus_Pa!r}")
        if not MODULUS_RANGE_PA[0] <= la.modulus_Pa <= MODULUS_RANGE_PA[1]:
            raise StructureError(f"{at}.modulus: must lie in [{MODULUS_RANGE_PA[0]:g}, "
                                 f"{MODULUS_RANGE_PA[1]:g}] Pa (0.1 MPa to 1000 GPa), got "
                                 f"{la.modulus_Pa!r}"
                                 + ("; a modulus in MPa typed as Pa?"
                                    if la.modulus_Pa < MODULUS_RANGE_PA[0] else ""))
        if not (math.isfinite(la.poisson) and 0 < la.poisson < 0.5):
            raise StructureError(f"{at}.poisson: must lie in (0, 0.5), got {la.poisson!r}")
        if i == last and la.interface is not None:
            raise StructureError(f"{at}.interface: the last layer is a half-space with no "
                                 f"interface below it, got {la.interface!r}; remove it")
        if i < last and la.interface not in INTERFACES:
            raise StructureError(f"{at}.interface: must be \"bonded\" or \"frictionless\", "
                                 f"got {la.interface!r}")


def _allowed(loc: list[str]) -> tuple[str, ...]:
    if loc[:1] == ["layer"] and len(loc) > 2:
        return tuple(_Layer.model_fields)
    return tuple(_Pavement.model_fields)


def _message(where: str, exc: ValidationError) -> str:
    errors = exc.errors()
    # a misspelt key is also a missing one: name the unknown key (and its closest allowed
    # one) rather than the required key it stands for
    err = next((e for e in errors if e["type"] == "extra_forbidden"), errors[0])
    loc = [str(p) for p in err["loc"]]
    place = "pavement"
    rest = list(loc)
    if rest[:1] == ["layer"] and len(rest) > 1 and rest[1].isdigit():
        place = f"pavement.layer[{int(rest[1]) + 1}]"
        rest = rest[2:]
    elif rest[:1] == ["layer"]:
        place, rest = "pavement.layer", rest[1:]
    rest = [r for r in rest if not r.isdigit() and not r.startswith("function-")]
    kind = err["type"]
    if kind == "extra_forbidden":
        key = rest[-1] if rest else "?"
        return unknown_key_message(f"{where}: {place}", key, _allowed(loc))
    field_name = rest[0] if rest else ""
    at = f"{place}.{field_name}" if field_name else place
    if kind == "missing":
        what = {"modulus": " (Young's modulus in Pa)", "poisson": " (Poisson's ratio)"}
        return f"{where}: {at}: missing{what.get(field_name, '')}"
    msg = str(err["msg"]).removeprefix("Value error, ")
    if kind in ("float_type", "string_type", "tuple_type", "model_type"):
        kinds = {"float_type": "a number", "string_type": "a string",
                 "tuple_type": "an array of tables [[pavement.layer]]",
                 "model_type": "a table"}
        msg = f"must be {kinds[kind]}"
    if ": " in msg and not field_name:  # a model-level check names its own field
        key, msg = msg.split(": ", 1)
        at = f"{place}.{key}"
    shown = err.get("input")
    got = "" if isinstance(shown, (dict, list, tuple)) else f", got {shown!r}"
    return f"{where}: {at}: {msg}{got}"


def structure_from_dict(data: Any, where: str = "<structure>") -> Structure:
    """Validate a parsed structure document (``{"pavement": {"layer": [...]}}``).

    Parameters
    ----------
    data : dict
        The TOML document.
    where : str
        The file or preset, for messages.

    Raises
    ------
    StructureError
        One line naming `where`, the layer and the field.

    Examples
    --------
    One layer is a homogeneous half-space, with no thickness and no interface below:

    >>> soil = structure_from_dict({"pavement": {"layer": [{"modulus": 1e8, "poisson": 0.35}]}})
    >>> soil.n_layers, soil.layers[0].thickness_m, soil.layers[0].interface
    (1, None, None)
    """
    if not isinstance(data, dict):
        raise StructureError(f"{where}: a structure file must be a TOML document")
    extra = [k for k in data if k != "pavement"]
    if extra:
        near = closest_key(extra[0], ["pavement"])
        raise StructureError(f"{where}: unknown top-level key '{extra[0]}'; "
                             + (f"did you mean '{near}'? " if near else "")
                             + "allowed: pavement (a [pavement] table with [[pavement.layer]] "
                             "entries)")
    table = data.get("pavement")
    if not isinstance(table, dict):
        raise StructureError(f"{where}: missing the [pavement] table with [[pavement.layer]] "
                             "entries")
    try:
        parsed = _Pavement.model_validate(table)
    except ValidationError as exc:
        raise StructureError(_message(where, exc)) from None
    raw = parsed.layer
    last = len(raw) - 1
    layers = tuple(
        Layer(
            name=la.name or f"layer {i + 1}",
            thickness_m=la.thickness,
            modulus_Pa=la.modulus,
            poisson=la.poisson,
            interface=None if i == last and la.interface is None else (la.interface or "bonded"),
            air_voids_percent=la.air_voids,
            binder_volume_percent=la.binder_volume,
        )
        for i, la in enumerate(raw)
    )
    name = parsed.name or (Path(where).stem if where != "<structure>" else "structure")
    return Structure(layers=layers, name=name, source=where, reference=parsed.source)


def preset_names() -> tuple[str, ...]:
    """Names of the bundled structure presets (``pitchroll/data/structures/*.toml``).

    Examples
    --------
    >>> preset_names()
    ('medium', 'thick', 'thin')
    """
    folder = resources.files("pitchroll.data").joinpath(PRESET_FOLDER)
    return tuple(sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml")))


def preset_path(name: str) -> Path:
    """The TOML file of preset `name`."""
    return Path(str(resources.files("pitchroll.data").joinpath(f"{PRESET_FOLDER}/{name}.toml")))


def load_structure(path_or_preset: str | Path | Structure) -> Structure:
    """Read a pavement structure: a TOML file, or the name of a bundled preset.

    Parameters
    ----------
    path_or_preset : str, Path or Structure
        A structure file, a preset name (:func:`preset_names`), or a :class:`Structure`
        (returned as it is).

    Returns
    -------
    Structure

    Raises
    ------
    StructureError
        One line naming the file (or the presets) and the field.

    Examples
    --------
    A preset and its file read the same; the moduli are in Pa:

    >>> load_structure("medium").moduli_Pa.tolist()
    [3000000000.0, 200000000.0, 40000000.0]
    >>> load_structure(preset_path("medium")).layers == load_structure("medium").layers
    True
    """
    if isinstance(path_or_preset, Structure):
        return path_or_preset
    spec = str(path_or_preset)
    if not spec:  # Path("") is "." and would be called a folder
        raise StructureError("the structure name is empty ('' given): name a structure TOML "
                             f"file or a preset ({', '.join(preset_names())})")
    p = Path(spec)
    if not p.exists() and spec in preset_names():
        data = read_toml(preset_path(spec), "structure", StructureError)
        return structure_from_dict(data, spec)
    if not p.exists() and p.suffix.lower() != ".toml":
        raise StructureError(f"{spec}: no such structure file or preset; presets: "
                             f"{', '.join(preset_names())}")
    data = read_toml(p, "structure", StructureError)
    return structure_from_dict(data, spec)


__all__ = [
    "DEFAULT_AIR_VOIDS_PERCENT",
    "DEFAULT_BINDER_VOLUME_PERCENT",
    "INTERFACES",
    "MAX_LAYERS",
    "MODULUS_RANGE_PA",
    "THICKNESS_RANGE_M",
    "Layer",
    "Structure",
    "check_layers",
    "load_structure",
    "preset_names",
    "preset_path",
    "structure_from_dict",
]
