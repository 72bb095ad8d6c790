r"""Measured frequency responses: Universal File Format dataset 58 (ASCII and 58b) and CSV.

A modal test hands over its FRFs as UFF dataset 58 records (the format every
modal-test system exports; read here with `pyuff <https://pypi.org/project/pyuff/>`_).
Each record is one function of frequency between a *response* node and direction
and a *reference* node and direction.  What is read from each record:

* record 6, the function type: 4 (frequency response function) is fitted, 6
  (coherence) weights the FRF with the same response and reference; any other is
  refused;
* record 6, nodes and directions: only vertical motion is modelled, so a
  direction must be ±3 (±Z); a negative direction flips the sign;
* records 8–10, the ordinate (numerator) and its denominator: data type 8
  (displacement), 11 (velocity) or 12 (acceleration) over 13 (excitation force:
  receptance, mobility, accelerance) or over 8 (a displacement: a base-excitation
  rig's transmissibility), and the axis unit labels, converted to SI.

The dataset definitions are those of the SDRC *I-DEAS Universal File Format*
(dataset 58, "Function at Nodal DOF"), as implemented by pyuff.

The CSV form has one row per frequency: ``frequency_hz`` then, for each FRF, the
columns ``re <response>/<reference>`` and ``im <response>/<reference>``, where
``<response>`` and ``<reference>`` are ``NODE:DIR`` (e.g. ``1:+Z``), all in SI
units, and optionally ``coh <response>/<reference>``; comment lines before the
header (``# quantity = accelerance``) give the FRF type for the whole file.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from antibend.parameters import ParameterError, require

__all__ = [
    "FRF_TYPES",
    "MeasuredFRF",
    "read_csv",
    "read_measured",
    "read_uff",
    "write_uff",
]

#: FRF types: name → (response quantity, input kind).
FRF_TYPES = {
    "receptance": ("displacement", "force"),
    "mobility": ("velocity", "force"),
    "accelerance": ("acceleration", "force"),
    "transmissibility": ("displacement", "displacement"),
    "velocity transmissibility": ("velocity", "displacement"),
    "acceleration transmissibility": ("acceleration", "displacement"),
}
#: UFF 58 record 8/9 specific data types (pyuff's ``ordinate_spec_data_type``) of the quantities.
_UFF_QUANTITY = {8: "displacement", 11: "velocity", 12: "acceleration", 13: "force"}
#: SI unit labels written for each quantity.
_SI_LABELS = {"displacement": "m", "velocity": "m/s", "acceleration": "m/s^2", "force": "N"}
#: Record 8-10 data types written for each quantity (inverse of _UFF_QUANTITY).
_UFF_CODE = {"displacement": 8, "velocity": 11, "acceleration": 12, "force": 13}
#: Length and force exponents of each quantity (records 9-10).
_EXPONENTS = {"displacement": (1, 0), "velocity": (1, 0), "acceleration": (1, 0), "force": (0, 1)}
#: UFF 58 function types read.
_UFF_FRF, _UFF_COHERENCE = 4, 6
#: Unit labels understood, with their factor to SI (m, m/s, m/s², N); lower case, spaces removed.
_UNITS = {
    "displacement": {"m": 1.0, "mm": 1e-3, "um": 1e-6, "µm": 1e-6, "micron": 1e-6, "in": 0.0254},
    "velocity": {"m/s": 1.0, "mm/s": 1e-3, "in/s": 0.0254},
    "acceleration": {"m/s^2": 1.0, "m/s2": 1.0, "m/s²": 1.0, "mm/s^2": 1e-3, "mm/s2": 1e-3, "g": 9.80665},
    "force": {"n": 1.0, "kn": 1e3, "lbf": 4.4482216152605},
}
_DIRECTIONS = {3: "+Z", -3: "-Z"}


@dataclass(frozen=True)
class MeasuredFRF:
    """Measured FRFs on one frequency axis, in SI units.

    Attributes
    ----------
    frequency_hz : numpy.ndarray
        (n_freq,) frequencies [Hz].
    values : numpy.ndarray
        (n_freq, n_frf) complex FRFs, with the sign of the +Z directions [SI: m/N,
        (m/s)/N, (m/s²)/N or per metre for a displacement input].
    response_nodes, reference_nodes : tuple of int
        UFF node numbers of each FRF's response and reference.
    quantities : tuple of str
        Response quantity of each FRF: ``"displacement"``, ``"velocity"`` or ``"acceleration"``.
    input_kind : str
        ``"force"`` or ``"displacement"`` (the denominator of every FRF).
    coherence : numpy.ndarray or None
        (n_freq, n_frf) ordinary coherence in [0, 1] where the file gives it (NaN for none).
    source : str
        The file read.
    header : tuple of str
        The descriptive header lines of the records (UFF records 1–5).
    """

    frequency_hz: np.ndarray
    values: np.ndarray
    response_nodes: tuple[int, ...]
    reference_nodes: tuple[int, ...]
    quantities: tuple[str, ...]
    input_kind: str
    coherence: np.ndarray | None = None
    source: str = ""
    header: tuple[str, ...] = field(default=())

    @property
    def n_frf(self) -> int:
        return self.values.shape[1]

    @property
    def labels(self) -> tuple[str, ...]:
        """``"<response>/<reference>"`` node labels of the FRFs."""
        return tuple(f"{r}/{q}" for r, q in zip(self.response_nodes, self.reference_nodes))

    def frf_type(self, i: int) -> str:
        """The name of FRF ``i``'s type (``"receptance"``, ``"accelerance"``, …).

        Parameters
        ----------
        i : int
            Column of the FRF.
        """
        for name, spec in FRF_TYPES.items():
            if spec == (self.quantities[i], self.input_kind):
                return name
        raise KeyError(i)

    def band(self, f_min: float | None, f_max: float | None) -> MeasuredFRF:
        """The data between ``f_min`` and ``f_max``, inclusive.

        Parameters
        ----------
        f_min, f_max : float or None
            Band limits [Hz] (None: no limit).
        """
        lo = -math.inf if f_min is None else f_min
        hi = math.inf if f_max is None else f_max
        keep = (self.frequency_hz >= lo) & (self.frequency_hz <= hi)
        if keep.sum() < 2:
            raise ParameterError(
                "f_min/f_max",
                (f_min, f_max),
                f"must keep at least 2 measured frequencies (the data span {self.frequency_hz.min():g}–"
                f"{self.frequency_hz.max():g} Hz)",
            )
        coh = None if self.coherence is None else self.coherence[keep]
        return MeasuredFRF(
            self.frequency_hz[keep],
            self.values[keep],
            self.response_nodes,
            self.reference_nodes,
            self.quantities,
            self.input_kind,
            coh,
            self.source,
            self.header,
        )


def _unit_factor(label: str, quantity: str, where: str) -> float:
    text = str(label).strip().replace(" ", "").lower().replace("**", "^")
    if text in ("", "none", "nan"):
        return 1.0  # no label: SI, as the file's dataset 164 default
    table = _UNITS[quantity]
    if text not in table:
        raise ParameterError(where, label, f"is not a known {quantity} unit ({', '.join(table)})")
    return table[text]


def _direction(value, where: str) -> float:
    d = int(value)
    if d not in _DIRECTIONS:
        raise ParameterError(where, d, "must be 3 or -3 (±Z): the model has vertical motion only")
    return float(np.sign(d))


def _frf_from_uff_record(rec: dict, where: str):
    """(response node, reference node, quantity, input kind, SI factor with signs) of one FRF record."""
    for key in ("rsp_node", "rsp_dir", "ref_node", "ref_dir", "x", "data"):
        if key not in rec:
            raise ParameterError(where, "(malformed)", f"has no {key} field: not a dataset 58 function")
    num = _UFF_QUANTITY.get(int(rec.get("ordinate_spec_data_type", 0)))
    den = _UFF_QUANTITY.get(int(rec.get("orddenom_spec_data_type", 0)))
    if num not in ("displacement", "velocity", "acceleration"):
        raise ParameterError(
            where,
            rec.get("ordinate_spec_data_type"),
            "ordinate data type must be 8 (displacement), 11 (velocity) or 12 (acceleration)",
        )
    if den not in ("force", "displacement"):
        raise ParameterError(
            where,
            rec.get("orddenom_spec_data_type"),
            "ordinate denominator data type must be 13 (force) or 8 (displacement)",
        )
    factor = _unit_factor(rec.get("ordinate_axis_units_lab", ""), num, f"{where} ordinate unit")
    factor /= _unit_factor(rec.get("orddenom_axis_units_lab", ""), den, f"{where} denominator unit")
    factor *= _direction(rec["rsp_dir"], f"{where} response direction")
    factor *= _direction(rec["ref_dir"], f"{where} reference direction")
    return int(rec["rsp_node"]), int(rec["ref_node"]), num, den, factor


def _assemble(frfs, coherences, source: str, header) -> MeasuredFRF:
    """Join FRF columns ``(where, rsp, ref, quantity, kind, x, values)`` on one frequency axis."""
    if not frfs:
        raise ParameterError("path", source, "holds no frequency response function (UFF 58 function type 4)")
    x = frfs[0][5]
    kinds = {f[4] for f in frfs}
    if len(kinds) > 1:
        raise ParameterError("path", source, "mixes force and displacement inputs; fit one kind at a time")
    seen = set()
    for where, rsp, ref, _, _, xi, _ in frfs:
        if xi.shape != x.shape or not np.allclose(xi, x, rtol=1e-9, atol=0.0):
            raise ParameterError(where, f"{rsp}/{ref}", "must share the frequency axis of the first FRF")
        if (rsp, ref) in seen:
            raise ParameterError(where, f"{rsp}/{ref}", "repeats an FRF already read")
        seen.add((rsp, ref))
    if not (np.all(np.isfinite(x)) and np.all(np.diff(x) > 0)):
        raise ParameterError(frfs[0][0], "(frequencies)", "must be finite and increasing")
    values = np.column_stack([f[6] for f in frfs])
    if not np.all(np.isfinite(values)):
        raise ParameterError("path", source, "has FRF values that are not finite")
    coherence = None
    if coherences:
        coherence = np.full(values.shape, np.nan)
        index = {(f[1], f[2]): i for i, f in enumerate(frfs)}
        for where, rsp, ref, xi, c in coherences:
            if (rsp, ref) not in index:
                raise ParameterError(where, f"{rsp}/{ref}", "is a coherence without an FRF of the same nodes")
            if xi.shape != x.shape or not np.allclose(xi, x, rtol=1e-9, atol=0.0):
                raise ParameterError(where, f"{rsp}/{ref}", "must share the frequency axis of its FRF")
            c = np.real(np.asarray(c, dtype=complex))
            if np.any((c < 0) | (c > 1 + 1e-9)) or not np.all(np.isfinite(c)):
                raise ParameterError(where, f"{rsp}/{ref}", "coherence must lie in [0, 1]")
            coherence[:, index[(rsp, ref)]] = c
    return MeasuredFRF(
        np.asarray(x, float),
        values,
        tuple(f[1] for f in frfs),
        tuple(f[2] for f in frfs),
        tuple(f[3] for f in frfs),
        frfs[0][4],
        coherence,
        source,
        tuple(header),
    )


def read_uff(path) -> MeasuredFRF:
    """Read the dataset 58 records of a UFF file (ASCII or binary 58b) with pyuff.

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    MeasuredFRF
        Every FRF (function type 4) of the file, converted to SI, with the
        coherences (function type 6) of the same nodes.

    Raises
    ------
    ParameterError
        A file that cannot be read, a record of another function type, or a
        direction, data type or unit that is not supported, naming the record.
    """
    pyuff = require("pyuff", "reading UFF files", "calibration")
    path = Path(path)
    if not path.is_file():
        raise ParameterError("path", str(path), "file not found")
    try:
        sets = pyuff.UFF(str(path)).read_sets()
    except Exception as err:  # pyuff raises bare Exceptions and parsing errors of every kind
        raise ParameterError("path", str(path), f"is not a readable UFF file ({type(err).__name__}: {err})") from None
    if isinstance(sets, dict):
        sets = [sets]
    frfs, coherences, header = [], [], []
    for i, rec in enumerate(sets, 1):
        if rec.get("type") != 58:
            continue  # other datasets (units 164, nodes 15/2411) carry no functions
        where = f"{path.name} record {i}"
        func = int(rec.get("func_type", -1))
        if func not in (_UFF_FRF, _UFF_COHERENCE):
            raise ParameterError(where, func, "function type must be 4 (frequency response function) or 6 (coherence)")
        if not header:
            header = [str(rec.get(f"id{j}", "")).strip() for j in range(1, 6)]
        x = np.asarray(rec.get("x", []), float)
        data = np.asarray(rec.get("data", []))
        if x.ndim != 1 or data.shape != x.shape or x.size < 2:
            raise ParameterError(where, "(malformed)", "needs as many ordinates as abscissae, at least 2")
        if func == _UFF_COHERENCE:
            coherences.append((where, int(rec["rsp_node"]), int(rec["ref_node"]), x, data))
            continue
        rsp, ref, num, den, factor = _frf_from_uff_record(rec, where)
        frfs.append((where, rsp, ref, num, den, x, factor * np.asarray(data, dtype=complex)))
    return _assemble(frfs, coherences, str(path), header)


_CSV_COLUMN = re.compile(r"^(re|im|coh)\s+(\d+):([+-]?Z)/(\d+):([+-]?Z)$", re.IGNORECASE)


def read_csv(path) -> MeasuredFRF:
    """Read measured FRFs from the plain CSV form (module docstring), in SI units.

    Parameters
    ----------
    path : str or Path
        The file.
    """
    import pandas as pd

    path = Path(path)
    if not path.is_file():
        raise ParameterError("path", str(path), "file not found")
    quantity = "receptance"
    header = []
    with path.open(encoding="utf-8") as fh:
        for line in fh:
            if not line.startswith("#"):
                break
            text = line[1:].strip()
            header.append(text)
            key, sep, value = text.partition("=")
            if sep and key.strip() == "quantity":
                quantity = value.strip()
    if quantity not in FRF_TYPES:
        raise ParameterError(f"{path.name} quantity", quantity, f"must be one of {', '.join(FRF_TYPES)}")
    num, kind = FRF_TYPES[quantity]
    try:
        df = pd.read_csv(path, comment="#")
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as err:
        raise ParameterError("path", str(path), f"is not a readable CSV file ({err})") from None
    if "frequency_hz" not in df.columns:
        raise ParameterError(f"{path.name} header", list(df.columns)[:3], "must start with frequency_hz")
    x = pd.to_numeric(df["frequency_hz"], errors="coerce").to_numpy(float)
    parts: dict[tuple[int, int], dict[str, np.ndarray]] = {}
    signs = {}
    for col in df.columns[1:]:
        match = _CSV_COLUMN.match(str(col).strip())
        if not match:
            raise ParameterError(f"{path.name} column", col, "must be 're|im|coh NODE:±Z/NODE:±Z'")
        part, rsp, rdir, ref, qdir = match.groups()
        sign = (-1.0 if rdir.startswith("-") else 1.0) * (-1.0 if qdir.startswith("-") else 1.0)
        key = (int(rsp), int(ref))
        signs[key] = sign
        parts.setdefault(key, {})[part.lower()] = pd.to_numeric(df[col], errors="coerce").to_numpy(float)
    frfs, coherences = [], []
    for (rsp, ref), cols in parts.items():
        where = f"{path.name} FRF {rsp}/{ref}"
        if "re" not in cols or "im" not in cols:
            raise ParameterError(where, sorted(cols), "needs both an 're' and an 'im' column")
        frfs.append((where, rsp, ref, num, kind, x, signs[(rsp, ref)] * (cols["re"] + 1j * cols["im"])))
        if "coh" in cols:
            coherences.append((where, rsp, ref, x, cols["coh"]))
    return _assemble(frfs, coherences, str(path), header)


def read_measured(path) -> MeasuredFRF:
    """Read measured FRFs as CSV (``.csv``) or UFF (anything else: ``.uff``, ``.unv``, ``.58``).

    Parameters
    ----------
    path : str or Path
        The file.
    """
    return read_csv(path) if Path(path).suffix.lower() == ".csv" else read_uff(path)


def write_uff(measured: MeasuredFRF, path, header=(), binary: bool = False) -> Path:
    """Write ``measured`` as UFF dataset 58 records (ASCII, or 58b with ``binary``) with pyuff.

    Every FRF is written in SI units with +Z response and reference directions,
    evenly spaced in frequency if the data are (else with its abscissae), each
    followed by its coherence when ``measured`` has one.  ``header`` gives the
    records' five descriptive lines (id1–id5, 80 characters each at most).

    Parameters
    ----------
    measured : MeasuredFRF
        The FRFs (and coherences).
    path : str or Path
        The file to write (replaced if it exists).
    header : sequence of str
        Up to five header lines.
    binary : bool
        Write binary 58b records.
    """
    pyuff = require("pyuff", "writing UFF files", "calibration")
    path = Path(path)
    f = measured.frequency_hz
    even = bool(np.allclose(np.diff(f), f[1] - f[0], rtol=1e-9, atol=0.0))
    ids = [str(h)[:80] for h in (list(header) + [""] * 5)[:5]]
    ids = [i if i else "NONE" for i in ids]
    den = measured.input_kind

    def record(i, func, data, num):
        rec = {
            "type": 58,
            "binary": int(binary),
            "func_type": func,
            "rsp_node": measured.response_nodes[i],
            "rsp_dir": 3,
            "ref_node": measured.reference_nodes[i],
            "ref_dir": 3,
            "abscissa_spacing": int(even),
            "abscissa_spec_data_type": 18,
            "abscissa_axis_units_lab": "Hz",
            "data": data,
            "x": f,
        }
        rec.update({f"id{j + 1}": ids[j] for j in range(5)})
        rec.update(ordinate_spec_data_type=0, orddenom_spec_data_type=0)  # coherence: dimensionless
        if func == _UFF_FRF:
            rec.update(
                ordinate_spec_data_type=_UFF_CODE[num],
                ordinate_len_unit_exp=_EXPONENTS[num][0],
                ordinate_force_unit_exp=_EXPONENTS[num][1],
                ordinate_axis_units_lab=_SI_LABELS[num],
                orddenom_spec_data_type=_UFF_CODE[den],
                orddenom_len_unit_exp=_EXPONENTS[den][0],
                orddenom_force_unit_exp=_EXPONENTS[den][1],
                orddenom_axis_units_lab=_SI_LABELS[den],
            )
        return rec

    sets = []
    for i in range(measured.n_frf):
        sets.append(record(i, _UFF_FRF, np.asarray(measured.values[:, i], complex), measured.quantities[i]))
        if measured.coherence is not None and np.all(np.isfinite(measured.coherence[:, i])):
            sets.append(record(i, _UFF_COHERENCE, np.asarray(measured.coherence[:, i], float), None))
    if path.exists():
        path.unlink()
    import gc
    import warnings

    with warnings.catch_warnings():
        # pyuff's 58b writer reopens the file per record and leaves the handles to the collector
        warnings.simplefilter("ignore", ResourceWarning)
        pyuff.UFF(str(path)).write_sets(sets, mode="add")
        gc.collect()
    return path
