"""Results in the files engineers open: CSV, NetCDF, Excel (written through
:mod:`pitchroll.base.files`, atomically and never over an input)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from pitchroll.base.errors import OptionError
from pitchroll.base.files import atomic_path
from pitchroll.base.result import Result


def write_histories_csv(result: Result, path: str | Path) -> None:
    """Force, rate and total-load histories per contact, columns with units and contact labels
    (``force_left_N``, ``rate_left_N_per_s``, ``load_left_N`` ...;
    :func:`pitchroll.base.names.contact_column`).

    Examples
    --------
    Read back, each total load is the dynamic force plus the static load:

    >>> import tempfile
    >>> from pathlib import Path
    >>> from pitchroll.road.synthetic import synthesize
    >>> from pitchroll.solvers.solve import analyze
    >>> from pitchroll.vehicles.loading import load
    >>> result = analyze(synthesize(100.0, 0.1, iso_class="B", seed=5),
    ...                  load("seed-truck-axle", model="quarter"), 20.0)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = Path(folder) / "histories.csv"
    ...     write_histories_csv(result, path)
    ...     header = path.read_text().splitlines()[0]
    ...     table = np.loadtxt(path, delimiter=",", skiprows=1)
    >>> header
    'distance_m,time_s,force_wheel_N,rate_wheel_N_per_s,load_wheel_N'
    >>> bool(np.allclose(table[:, 4] - table[:, 2], result.static_load_N[0], rtol=1e-7))
    True
    """
    if result.distance_m is None or result.force_N is None or result.rate_N_per_s is None:
        raise OptionError("the result holds no force histories (computed with histories=False)")
    from pitchroll.base.names import contact_column

    cols = [result.distance_m, result.distance_m / result.speed_m_s - result.window_m[0] /
            result.speed_m_s]
    names = ["distance_m", "time_s"]
    for i, label in enumerate(result.labels):  # glossary names: force_left_N, rate_left_N_per_s
        # the total load (static + dynamic; with the nonlinear solver what the tire applies)
        cols += [result.force_N[i], result.rate_N_per_s[i],
                 result.force_N[i] + result.static_load_N[i]]
        names += [contact_column("force", label), contact_column("rate", label),
                  contact_column("load", label)]
    with atomic_path(path) as tmp:
        np.savetxt(tmp, np.column_stack(cols), delimiter=",", header=",".join(names),
                   comments="", fmt="%.9g")


#: The per-contact quantities of a sweep, in the order of every table.
SWEEP_QUANTITIES = ("dlc", "rdf_std", "force_std", "static_load", "lift_off_fraction")


def _sweep_arrays(result: Any) -> dict[str, Any]:
    """The per-contact arrays of a sweep by glossary key (shape ``(..., contact)``)."""
    shape = result.force_std_N.shape
    arrays = {"dlc": result.dlc, "rdf_std": result.rate_std_N_per_s,
              "force_std": result.force_std_N,
              "static_load": np.broadcast_to(result.static_load_N, shape)}
    if getattr(result, "lift_off_fraction", None) is not None:
        arrays["lift_off_fraction"] = result.lift_off_fraction
    return arrays


def _sweep_points(result: Any) -> Any:
    """(index, the point's coordinates by glossary key) of every point, in grid order."""
    import itertools

    from pitchroll.runs.sweep_result import glossary_dim

    names = list(result.swept)
    speeds = result.speeds_kmh  # once: the property makes the whole tuple
    axes = [range(len(result.profiles)), range(len(speeds))]
    axes += [range(len(v)) for v in result.swept.values()]
    for index in itertools.product(*axes):
        point: dict[str, Any] = {"profile": result.profiles[index[0]],
                                 "speed": speeds[index[1]]}
        for n, i in zip(names, index[2:], strict=True):
            point[glossary_dim(n)] = result.swept[n][i]
        yield index, point


def sweep_table(result: Any) -> Any:
    """The sweep as a long ``pandas.DataFrame``: one row per point and contact (named by its
    label, :data:`pitchroll.base.result.CONTACT_LABELS`), the glossary's CSV columns (units
    as suffixes, :mod:`pitchroll.base.names`).

    Examples
    --------
    One row per point and contact, each DLC the sweep's:

    >>> from pitchroll.road.synthetic import synthesize
    >>> from pitchroll.runs.sweep import run_sweep
    >>> from pitchroll.vehicles.two_contact import preset
    >>> swept = run_sweep([synthesize(100.0, 0.1, iso_class="B", seed=5)],
    ...                   preset("seed-truck-axle"), "axle", [20.0], {"beta": [0.05, 0.25]})
    >>> table = sweep_table(swept)
    >>> len(table), table["contact"].tolist()
    (4, ['left', 'right', 'left', 'right'])
    >>> bool(np.allclose(table["dlc"], swept.dlc.ravel()))
    True
    """
    import pandas as pd

    from pitchroll.base.names import QUANTITIES, column_name
    from pitchroll.runs.sweep_result import unit_of

    units = {glossary_dim_of(n): unit_of(n) for n in result.swept}
    arrays = _sweep_arrays(result)
    rows = []
    for index, point in _sweep_points(result):
        base = {column_name(k, _unit(k, units)): v for k, v in point.items()}
        for c, label in enumerate(result.labels):
            row = {**base, "contact": label}
            for key in ("dlc", "rdf_std", "force_std", "static_load"):
                row[QUANTITIES[key].column] = arrays[key][(*index, c)]
            row[QUANTITIES["lead_in"].column] = result.lead_in_m[index]
            if "lift_off_fraction" in arrays:
                row["lift_off_fraction"] = arrays["lift_off_fraction"][(*index, c)]
            rows.append(row)
    return pd.DataFrame(rows)


def sweep_text(result: Any) -> str:
    """The long table of :func:`sweep_table` as ``pitchroll sweep`` prints it: the
    glossary's headers (``speed [km/h]``, ``DLC [-]``, ``std dF/dt [N/s]``)."""
    from pitchroll.base.names import QUANTITIES, column_name
    from pitchroll.base.names import header as glossary_header
    from pitchroll.runs.sweep_result import unit_of

    table = sweep_table(result)
    headers = {"speed_kmh": QUANTITIES["speed"].header}
    for n in result.swept:
        key = glossary_dim_of(n)
        headers[column_name(key, unit_of(n))] = glossary_header(key, unit_of(n))
    for key in (*SWEEP_QUANTITIES, "lead_in"):
        headers[QUANTITIES[key].column] = QUANTITIES[key].header
    return text_table(table.rename(columns=headers))


def text_table(frame: Any) -> str:
    """A ``pandas.DataFrame`` as a fixed-width table, columns two spaces apart (headers
    hold single spaces only: ``std dF/dt [N/s]``), numbers to 6 significant digits.

    Examples
    --------
    >>> import pandas as pd
    >>> print(text_table(pd.DataFrame({"speed [km/h]": [60.0, 80.0], "DLC [-]": [0.1, 1 / 3]})))
    speed [km/h]    DLC [-]
              60        0.1
              80   0.333333
    """
    def cell(v: Any) -> str:
        return f"{v:.6g}" if isinstance(v, float) else str(v)

    columns = [[str(c), *(cell(v) for v in frame[c])] for c in frame.columns]
    widths = [max(len(x) for x in col) for col in columns]
    rows = zip(*columns, strict=True)
    return "\n".join("  ".join(x.rjust(w) for x, w in zip(row, widths, strict=True))
                     for row in rows)


def glossary_dim_of(name: str) -> str:
    """The glossary's name of a swept parameter
    (:func:`pitchroll.runs.sweep_result.glossary_dim`)."""
    from pitchroll.runs.sweep_result import glossary_dim

    return glossary_dim(name)


def _unit(key: str, swept_units: dict[str, str]) -> str:
    from pitchroll.base.names import QUANTITIES

    if key in swept_units:
        return swept_units[key]
    return QUANTITIES[key].unit if key in QUANTITIES else "-"


def sweep_sheet(result: Any) -> Any:
    """The sweep as one wide ``pandas.DataFrame`` (the workbook's ``results`` sheet): one
    row per point, one column per quantity and contact, headed by the glossary's headers
    (``DLC left [-]``, ``std dF/dt axle 1 left [N/s]``), numbers as numbers."""
    import pandas as pd

    from pitchroll.base.names import QUANTITIES, contact_header
    from pitchroll.base.names import header as glossary_header
    from pitchroll.runs.sweep_result import unit_of

    units = {glossary_dim_of(n): unit_of(n) for n in result.swept}
    arrays = _sweep_arrays(result)
    rows = []
    for index, point in _sweep_points(result):
        row: dict[str, Any] = {}
        for key, value in point.items():
            name = "profile" if key == "profile" else glossary_header(key, _unit(key, units))
            row[name] = value
        row[QUANTITIES["lead_in"].header] = float(result.lead_in_m[index])
        for key, values in arrays.items():
            for c, label in enumerate(result.labels):
                row[contact_header(key, label)] = float(values[(*index, c)])
        rows.append(row)
    return pd.DataFrame(rows)


def sweep_settings(result: Any) -> Any:
    """Every setting of a sweep as rows (``setting``, ``value``, ``unit``, ``contact``; the
    workbook's ``settings`` sheet): model, solver, boundary, the swept dimensions, every
    profile, speed and swept value, each contact's footprint, pitchroll's version, the warnings."""
    import pandas as pd

    from pitchroll import __version__
    from pitchroll.runs.sweep_result import glossary_dim, unit_of

    rows: list[tuple[str, Any, str, str]] = [
        ("model", result.model, "", ""), ("solver", result.solver, "", ""),
        ("boundary", result.boundary, "", ""),
        ("vehicle", getattr(result.vehicle, "name", ""), "", ""),
        ("swept", ", ".join(result.swept_dims) or "-", "", ""),
    ]
    rows += [("profile", p, "", "") for p in result.profiles]
    rows += [("speed", v, "km/h", "") for v in result.speeds_kmh]
    for name, values in result.swept.items():
        rows += [(glossary_dim(name), float(v), unit_of(name), "") for v in values]
    rows += [("footprint_m", float(f), "m", label)
             for label, f in zip(result.labels, result.footprint_m, strict=False)]
    rows += [("pitchroll_version", __version__, "", ""), ("software", "pitchroll", "", "")]
    rows += [("warnings", w, "", "") for w in result.warnings]
    return pd.DataFrame(rows, columns=["setting", "value", "unit", "contact"])


def vehicle_rows(vehicle: Any) -> Any:
    """A vehicle's fields as rows (``field``, ``value``, ``unit``), numbers as numbers: a
    pair field as ``<field>_1``, ``<field>_2`` (the sweep's names of its contacts), a whole
    vehicle's as ``axle.3.tire_stiffness`` (its table and number).

    Examples
    --------
    >>> from pitchroll.vehicles.two_contact import preset
    >>> rows = vehicle_rows(preset("seed-truck-axle")).set_index("field")
    >>> rows.loc["tire_stiffness_2", "unit"], float(rows.loc["alpha", "value"])
    ('N/m', 0.5)
    """
    import pandas as pd

    from pitchroll.base.names import QUANTITIES

    def unit(name: str) -> str:
        q = QUANTITIES.get(name)
        return q.unit if q is not None else ""

    rows: list[tuple[str, Any, str]] = []

    def add(path: str, field: str, value: Any) -> None:
        if isinstance(value, dict):
            for k, v in value.items():
                add(f"{path}.{k}", k, v)
        elif isinstance(value, (list, tuple)) and value and all(
                isinstance(v, dict) for v in value):
            for i, v in enumerate(value):
                add(f"{path}.{i + 1}", field, v)
        elif isinstance(value, (list, tuple)):
            for i, v in enumerate(value):
                rows.append((f"{path}_{i + 1}", v, unit(field)))
        else:
            rows.append((path, value, unit(field)))

    for key, value in vehicle.to_dict().items():
        add(key, key, value)
    return pd.DataFrame(rows, columns=["field", "value", "unit"])


def write_netcdf(ds: Any, path: str | Path) -> None:
    """Write an ``xarray.Dataset`` to NetCDF4 as CF-1.10 wants it: no ``_FillValue`` on
    coordinates (nor on variables, whose values are all finite here)."""
    encoding = {name: {"_FillValue": None} for name in ds.variables
                if ds[name].dtype.kind in "fc"}
    ds.to_netcdf(path, engine="netcdf4", encoding=encoding)


def write_sweep(result: Any, path: str | Path) -> None:
    """Write a sweep to ``.nc`` (NetCDF4, CF-1.10), ``.csv`` (long table) or ``.xlsx``
    (sheets ``results``: one row per point; ``settings``; ``vehicle``), atomically."""
    target = Path(path)
    suffix = target.suffix.lower()
    if suffix not in (".nc", ".csv", ".xlsx"):
        raise OptionError(
            f"--out {target}: unknown output type '{target.suffix}'; allowed: .nc, .csv, .xlsx"
        )
    with atomic_path(target) as tmp:
        if suffix == ".nc":
            write_netcdf(result.to_dataset(), tmp)
        elif suffix == ".csv":
            sweep_table(result).to_csv(tmp, index=False, float_format="%.10g")
        else:
            _write_sweep_xlsx(result, tmp)


def _write_sweep_xlsx(result: Any, path: Path) -> None:
    import pandas as pd

    with pd.ExcelWriter(path, engine="openpyxl") as xl:
        for name, table in (("results", sweep_sheet(result)),
                            ("settings", sweep_settings(result)),
                            ("vehicle", vehicle_rows(result.vehicle))):
            table.to_excel(xl, sheet_name=name, index=False)
            sheet = xl.sheets[name]
            sheet.freeze_panes = "A2"  # the header stays in view
            for column in sheet.columns:
                width = max(len(str(c.value)) for c in column[:50] if c.value is not None)
                sheet.column_dimensions[column[0].column_letter].width = min(60, width + 2)
