"""The answer of a sweep: statistics over a parameter grid, as arrays, a table or a Dataset.

One result for every vehicle (:func:`pitchroll.runs.sweep.run_sweep` for the seed's models,
:func:`pitchroll.runs.vehicle_sweep.sweep_description` for any other description), so that
every output (JSON, NetCDF, CSV, Excel, figures) is built once.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from pitchroll.vehicles.two_contact import FIELD_UNITS

#: Unit of every sweepable parameter: the two-contact vehicle's fields, the bicycle's
#: spacing and a whole vehicle's fields (``axle.3.x``, ``body.2.mass``: the last part names it).
UNITS = {**FIELD_UNITS, "spacing_m": "m",
         # a whole vehicle's fields (axle.3.x, body.2.mass ...: the last part names the unit)
         "mass": "kg", "pitch_inertia": "kg m^2", "roll_inertia": "kg m^2", "x": "m", "y": "m",
         "track_width": "m"}


def glossary_dim(name: str) -> str:
    """The glossary's name of a swept parameter in the Dataset and JSON (the grid's
    ``spacing_m`` is ``spacing``; every other name is its own)."""
    return "spacing" if name == "spacing_m" else name


def unit_of(name: str) -> str:
    """Unit of a sweepable parameter."""
    base = name.rsplit(".", 1)[-1]
    base = base[:-2] if base[-2:] in ("_1", "_2") else base
    return UNITS.get(base, "-")


@dataclass(frozen=True)
class SweepResult:
    """Statistics over a parameter grid; arrays indexed ``(profile, speed, *swept, contact)``.

    Attributes
    ----------
    model, boundary : str
        ``model``: ``"axle"``, ``"bicycle"``, ``"quarter"`` or ``"vehicle"`` (any other
        description, :mod:`pitchroll.vehicles.description`).
    vehicle : Vehicle or WholeVehicle
        The base vehicle (the seed's parameters, or a whole vehicle's description).
    profiles : tuple of str
        Profile sources.
    speeds_m_s : tuple of float
        Speeds [m/s].
    swept : dict of str to tuple of float
        Swept parameters and their values, in dimension order.
    force_std_N, rate_std_N_per_s, static_load_N : ndarray
        std of dynamic force [N], std of dF/dt [N/s], static load [N].
    lead_in_m : ndarray, shape without the contact axis
        Lead-in excluded from each point's statistics [m].
    lift_off_fraction : ndarray or None
        Share of each point's window in which the linear total tire force (static +
        dynamic) is <= 0 [-]: the wheel would leave the road (None: not checked).
    footprint_m : tuple of float
        The base vehicle's tire footprint per contact [m] (:mod:`pitchroll.vehicles.tire`).
    solver : str
        ``"spectral"`` (linear, exact) or ``"nonlinear"`` (wheel lift-off).
    warnings : tuple of str
        The one-line warnings raised by the sweep (band-limited profiles, lift-off).
    contact_labels : tuple of str
        One label per contact; empty: the seed model's (``left``/``right`` ...).
    """

    model: str
    boundary: str
    vehicle: Any
    profiles: tuple[str, ...]
    speeds_m_s: tuple[float, ...]
    swept: dict[str, tuple[float, ...]]
    force_std_N: NDArray[np.float64]
    rate_std_N_per_s: NDArray[np.float64]
    static_load_N: NDArray[np.float64]
    lead_in_m: NDArray[np.float64]
    lift_off_fraction: NDArray[np.float64] | None = None
    footprint_m: tuple[float, ...] = ()
    warnings: tuple[str, ...] = ()
    solver: str = "spectral"
    contact_labels: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        from pitchroll.base.result import check_finite

        check_finite(", ".join(self.profiles), force_std_N=self.force_std_N,
                     rate_std_N_per_s=self.rate_std_N_per_s)

    @property
    def dlc(self) -> NDArray[np.float64]:
        """Dynamic load coefficient [-]."""
        return self.force_std_N / self.static_load_N

    @property
    def labels(self) -> tuple[str, ...]:
        """One label per contact (:data:`pitchroll.base.result.CONTACT_LABELS`)."""
        from pitchroll.base.result import CONTACT_LABELS

        if self.contact_labels:
            return self.contact_labels
        n = self.force_std_N.shape[-1]
        default = CONTACT_LABELS.get(self.model, ())
        return default if len(default) == n else tuple(f"contact {i + 1}" for i in range(n))

    @property
    def rdf_std_N_per_s(self) -> NDArray[np.float64]:
        """std of dF/dt [N/s] under the glossary's name (``rate_std_N_per_s``)."""
        return self.rate_std_N_per_s

    @property
    def dims(self) -> tuple[str, ...]:
        """Dimension names of the arrays."""
        return ("profile", "speed", *self.swept, "contact")

    @property
    def speeds_kmh(self) -> tuple[float, ...]:
        """Speeds [km/h] as the user typed them (60 / 3.6 * 3.6 is 60.00000000000001).

        Examples
        --------
        >>> from pitchroll.road.synthetic import synthesize
        >>> from pitchroll.runs.sweep import run_sweep
        >>> from pitchroll.vehicles.two_contact import preset
        >>> swept = run_sweep([synthesize(100.0, 0.1, iso_class="A", seed=9)],
        ...                   preset("seed-truck-axle"), "quarter", [60 / 3.6, 80 / 3.6])
        >>> swept.speeds_kmh, swept.dims, swept.swept_dims
        ((60.0, 80.0), ('profile', 'speed', 'contact'), ('speed',))
        >>> ds = swept.to_dataset()
        >>> ds["speed"].values.tolist(), ds["dlc"].attrs["units"]
        ([60.0, 80.0], '1')
        """
        return tuple(float(f"{s * 3.6:.12g}") for s in self.speeds_m_s)

    @property
    def swept_dims(self) -> tuple[str, ...]:
        """Every dimension the sweep varies, by its glossary name: ``profile`` and ``speed``
        when they hold more than one value, then the swept parameters (``spacing`` for the
        grid's ``spacing_m``)."""
        out = [n for n, v in (("profile", self.profiles), ("speed", self.speeds_m_s))
               if len(v) > 1]
        return (*out, *(glossary_dim(n) for n in self.swept))

    def to_dataset(self) -> Any:
        """The sweep as an ``xarray.Dataset``, names and units from the glossary
        (:mod:`pitchroll.base.names`): the ``speed`` coordinate in km/h as the CLI takes it,
        ``speed_m_s`` beside it, ``contact`` holding the contact labels, the swept spacing
        as ``spacing``; every variable and coordinate with its ``units`` and ``long_name``,
        the file's attributes by CF-1.10 (``Conventions``, pitchroll's version)."""
        import xarray as xr

        from pitchroll.base.names import netcdf_attrs, netcdf_global_attrs

        dims = ["profile", "speed", *(glossary_dim(n) for n in self.swept), "contact"]
        coords: dict[str, Any] = {
            "profile": ("profile", list(self.profiles), {"long_name": "profile source"}),
            # km/h as the user typed it: .sel(speed=60)
            "speed": ("speed", list(self.speeds_kmh), netcdf_attrs("speed")),
            "speed_m_s": ("speed", list(self.speeds_m_s), netcdf_attrs("speed_m_s")),
            "contact": ("contact", list(self.labels), {"long_name": "contact label"}),
        }
        for name, values in self.swept.items():
            dim = glossary_dim(name)
            try:
                attrs = netcdf_attrs(dim)
            except KeyError:  # a field the glossary does not hold: its unit at least
                from pitchroll.base.names import cf_units

                attrs = {"units": cf_units(unit_of(name)), "long_name": name}
            coords[dim] = (dim, list(values), attrs)
        variables: dict[str, Any] = {
            "dlc": (dims, self.dlc, netcdf_attrs("dlc")),
            "rdf_std": (dims, self.rate_std_N_per_s, netcdf_attrs("rdf_std")),
            "force_std": (dims, self.force_std_N, netcdf_attrs("force_std")),
            "static_load": (dims, np.broadcast_to(self.static_load_N, self.force_std_N.shape),
                            netcdf_attrs("static_load")),
            "lead_in": (dims[:-1], self.lead_in_m, netcdf_attrs("lead_in")),
        }
        if self.lift_off_fraction is not None:
            variables["lift_off_fraction"] = (dims, self.lift_off_fraction,
                                              netcdf_attrs("lift_off_fraction"))
        if self.footprint_m:
            variables["footprint_m"] = (("contact",), np.asarray(self.footprint_m, float),
                                        netcdf_attrs("footprint_m"))
        return xr.Dataset(
            variables,
            coords=coords,
            attrs={
                **netcdf_global_attrs(f"pitchroll sweep: DLC and std dF/dt of {self.model} "
                                      f"{getattr(self.vehicle, 'name', '')}".rstrip()),
                "model": self.model,
                "solver": self.solver,
                "boundary": self.boundary,
                "vehicle": _vehicle_text(self.vehicle),
                "swept": ",".join(self.swept_dims),
                "contacts": ",".join(self.labels),
                "warnings": "\n".join(self.warnings),
            },
        )

    def points(self) -> list[dict[str, Any]]:
        """The grid's points in grid order, as the CLI's JSON lists them."""
        out = []
        names = list(self.swept)
        speeds = self.speeds_kmh  # once: the property makes the whole tuple
        axes = [range(len(self.profiles)), range(len(speeds))]
        axes += [range(len(v)) for v in self.swept.values()]
        for index in itertools.product(*axes):
            values = {n: self.swept[n][i] for n, i in zip(names, index[2:], strict=True)}
            point: dict[str, Any] = {
                "profile": self.profiles[index[0]],
                "speed": speeds[index[1]],
            }
            if self.model != "vehicle":  # the seed's parameters of every point
                point["beta"] = (None if self.model == "quarter"
                                 else values.get("beta", self.vehicle.beta))
                point["alpha"] = values.get("alpha", self.vehicle.alpha)
                point["spacing"] = values.get("spacing_m")
            for n in names:
                if n not in ("beta", "alpha", "spacing_m"):
                    point[n] = values[n]
            point["dlc"] = self.dlc[index].tolist()
            point["rdf_std"] = self.rate_std_N_per_s[index].tolist()
            point["force_std"] = self.force_std_N[index].tolist()  # as analyze --json
            point["static_load"] = np.broadcast_to(
                self.static_load_N, self.force_std_N.shape)[index].tolist()
            point["lead_in"] = float(self.lead_in_m[index])
            if self.lift_off_fraction is not None:
                point["lift_off_fraction"] = self.lift_off_fraction[index].tolist()
            out.append(point)
        return out


def lift_off_line(lift: NDArray[np.float64]) -> str | None:
    """The one warning line of a sweep whose linear answers lift off somewhere, or None.

    Parameters
    ----------
    lift : ndarray, shape (..., n_contacts)
        Each point's share of the window with total tire force <= 0, per contact [-]
        (every axis but the last a dimension of the grid).
    """
    lift = np.asarray(lift, dtype=float)
    if lift.size == 0 or not np.any(lift > 0):
        return None
    count = int(np.count_nonzero(np.any(lift > 0, axis=-1)))
    return (f"the wheels leave the road at {count} of {lift[..., 0].size} sweep points "
            f"(up to {lift.max():.2%} of the time): the linear model pulls on the road "
            "there (lift_off_fraction in the results); use --solver nonlinear")


def _progress_bar(total: int, show: bool) -> Any:
    """The sweep's bar of points (:func:`pitchroll.base.progress.bar`): drawn with `show` or
    inside a command's :func:`pitchroll.base.progress.shown`, after one second."""
    from pitchroll.base.progress import bar

    return bar(total, "sweep", unit="pt", force=show)


def _vehicle_text(vehicle: Any) -> str:
    """The base vehicle as text for a file's attributes: the two-contact vehicle's TOML, or a
    description's JSON."""
    if hasattr(vehicle, "to_toml"):
        return str(vehicle.to_toml())
    import json

    return json.dumps(vehicle.to_dict())
