"""The car: one frozen value holding everything that belongs to one vehicle.

Every model and study of ridelib takes a :class:`Car` (and an
:class:`~ridelib.car.OperatingPoint`) as arguments; none looks one up. A car is read from a
car folder (:func:`Car.load`, :mod:`ridelib.car.folder`) and written back to one
(:meth:`Car.to_folder`); it is hashable, so results can be kept per car. Its values are
reached by path (``"body.sprung_mass_kg"``, ``"driveline.J6"``, ``"gears.3rd"``,
``"cycle.cycle_heat_cov"``), each with its unit, status and source (:meth:`Car.parameter`).
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import types

from .. import _checks, units
from ..engine.spec import EngineSpec
from ..params import Parameter
from .parts import (
    Aero,
    Body,
    Cushion,
    Driveline,
    DrivenAxle,
    FrontAxle,
    Occupant,
    RearAxle,
    SeatPosition,
    SlipDamping,
    Tyre,
    Vehicle18,
    static_axle_load_n,
)

#: The groups of a car's values, in the order of its folder: group -> what it holds.
GROUPS = {
    "geometry": "engine geometry (engine.toml [geometry])",
    "cycle": "engine cycle model (engine.toml [cycle])",
    "driveline": "the driveline chain's J, k, c (driveline.toml [params])",
    "gearbox": "final drive (driveline.toml [gearbox])",
    "gears": "gear ratios (driveline.toml [gearbox.gears])",
    "damping": "the driveline's loss factor (driveline.toml [damping])",
    "body": "sprung body (car.toml [body])",
    "front_axle": "front axle, both wheels (car.toml [front_axle])",
    "rear_axle": "rear axle, both wheels (car.toml [rear_axle])",
    "tyre": "tyres (car.toml [tyre])",
    "driven_axle": "driven axle's fore-aft bushes (car.toml [driven_axle])",
    "aero": "drag (car.toml [aero])",
    "cushion": "seat cushion (car.toml [cushion])",
    "occupant": "seated occupant (car.toml [occupant])",
    "seat_position": "seat positions (car.toml [seat_position])",
    "vehicle18": "overrides of the 18-DOF vehicle (car.toml [overrides.vehicle18])",
    "slip_damping": "override of the slip damping's axle load (car.toml "
                    "[overrides.slip_damping])",
}


@dataclasses.dataclass(frozen=True)
class Car:
    """One car (see the module docstring); made by :func:`Car.load` or :meth:`with_values`.

    Attributes
    ----------
    engine : ridelib.engine.EngineSpec
        Geometry, cycle model and pressure files.
    driveline : Driveline
        Layout, chain values, gearbox, loss factor (and the calibration record).
    body, front_axle, rear_axle, tyre, driven_axle, aero : parts
        The sprung body, both axles (both wheels each), the tyres, the driven axle's fore-aft
        bushes and the drag.
    cushion, occupant, seat_position : parts
        The seat and the person on it.
    vehicle18, slip_damping : parts
        Labelled overrides of single models (empty for a car whose models all derive from
        its own values).
    name : str
        What the car is (not compared: two cars with equal values are equal).
    provenance : mapping
        Path -> :class:`ridelib.params.Parameter` (unit, status, source, low, high) of every
        value (not compared).
    folder, variant : str
        Where it was read from and which value set (not compared).
    is_paper_car : bool
        The car folder says it is the paper's car (``paper_car = true`` in its
        ``car.toml``): only then are the paper's numbers drawn beside its results and its
        claims table compared with the paper (not compared).
    """

    engine: EngineSpec
    driveline: Driveline
    body: Body
    front_axle: FrontAxle
    rear_axle: RearAxle
    tyre: Tyre
    driven_axle: DrivenAxle
    aero: Aero
    cushion: Cushion
    occupant: Occupant
    seat_position: SeatPosition
    vehicle18: Vehicle18 = Vehicle18()
    slip_damping: SlipDamping = SlipDamping()
    name: str = dataclasses.field(default="", compare=False)
    provenance: types.MappingProxyType = dataclasses.field(
        default_factory=lambda: types.MappingProxyType({}), compare=False, repr=False)
    folder: str = dataclasses.field(default="", compare=False)
    variant: str = dataclasses.field(default="", compare=False)
    is_paper_car: bool = dataclasses.field(default=False, compare=False)

    def __post_init__(self):
        for f, cls in (("engine", EngineSpec), ("driveline", Driveline), ("body", Body),
                       ("front_axle", FrontAxle), ("rear_axle", RearAxle), ("tyre", Tyre),
                       ("driven_axle", DrivenAxle), ("aero", Aero), ("cushion", Cushion),
                       ("occupant", Occupant), ("seat_position", SeatPosition),
                       ("vehicle18", Vehicle18), ("slip_damping", SlipDamping)):
            if not isinstance(getattr(self, f), cls):
                raise ValueError(f"Car.{f} must be a {cls.__name__}, got "
                                 f"{type(getattr(self, f)).__name__}")
        # the chain fits the layout; kept (every model of the car reads it)
        object.__setattr__(self, "_chain", self.driveline.chain(self.engine.n_cylinders))
        if not isinstance(self.provenance, types.MappingProxyType):
            object.__setattr__(self, "provenance", types.MappingProxyType(dict(self.provenance)))

    def __hash__(self):
        # computed once: a car keys every kept result of a slider
        try:
            return self.__dict__["_hash"]
        except KeyError:
            h = hash(tuple(getattr(self, f.name) for f in dataclasses.fields(self) if f.compare))
            object.__setattr__(self, "_hash", h)
            return h

    def digest(self, parts=None) -> str:
        """SHA-256 of the car's values -- what ``==`` compares: not its name, provenance,
        folder or variant, nor where its pressure files lie (their contents' hashes are
        compared) -- the same in every process and session: a key of results stored on disk
        (:mod:`ridelib.store`). Equal cars have equal digests. ``parts`` (names of
        :data:`PARTS`): of those parts only, for a result that reads no other."""
        if parts is not None:
            unknown = sorted(set(parts) - set(PARTS))
            if unknown:
                raise ValueError(f"Car.digest: no parts {unknown}; the parts are {list(PARTS)}")
            text = ",".join(f"{n}={_canonical(getattr(self, n))}" for n in sorted(set(parts)))
            return hashlib.sha256(text.encode()).hexdigest()
        try:
            return self.__dict__["_digest"]
        except KeyError:
            d = hashlib.sha256(_canonical(self).encode()).hexdigest()
            object.__setattr__(self, "_digest", d)
            return d

    def __getstate__(self):
        # the kept hash is of this process (str hashes are salted per process): not pickled
        state = dict(self.__dict__)
        state.pop("_hash", None)
        state.pop("_digest", None)
        state["provenance"] = dict(self.provenance)
        return state

    def __setstate__(self, state):
        state = dict(state)
        state["provenance"] = types.MappingProxyType(state["provenance"])
        self.__dict__.update(state)

    # -- reading and writing -----------------------------------------------------------------
    @classmethod
    def load(cls, folder, variant: str | None = None) -> Car:
        """The car of a car folder (``data/cars/paper``); ``variant`` names a value set of its
        ``variants/`` folder (e.g. ``"plausible"``). See :mod:`ridelib.car.folder`."""
        from .folder import load

        return load(folder, variant, make=cls)

    def to_folder(self, path) -> str:
        """Write this car as a car folder at ``path`` (new or empty); :func:`Car.load` reads it
        back equal. Returns the folder."""
        from .folder import write

        return write(self, path)

    # -- values by path ---------------------------------------------------------------------
    def _part(self, group: str):
        _checks.one_of("group", group, tuple(GROUPS))
        inner = {"geometry": self.engine.geometry, "cycle": self.engine.cycle,
                 "driveline": self.driveline.values, "gearbox": self.driveline.gearbox,
                 "gears": self.driveline.gearbox, "damping": self.driveline.damping}
        return inner[group] if group in inner else getattr(self, group)

    def value(self, path: str):
        """The value at ``path`` (``"group.name"``; entry ``i`` of a list as ``name[i]``)."""
        group, name, idx = _split_path(path)
        part = self._part(group)
        if group == "gears":
            v = part.ratio(name)
        else:
            if part is None or not hasattr(part, name) or name.startswith("_"):
                raise ValueError(f"the car has no value {path!r}")
            v = getattr(part, name)
        return v if idx is None else v[idx]

    def parameter(self, path: str) -> Parameter:
        """The value at ``path`` with its unit, status, source and range."""
        group, name, idx = _split_path(path)
        key = f"{group}.{name}"
        p = self.provenance.get(key)
        if p is None:
            raise ValueError(f"the car has no documented value {key!r}")
        return dataclasses.replace(p, name=path, value=self.value(path))

    def parameters(self, group: str | None = None) -> dict[str, Parameter]:
        """Every documented value (of ``group``), path -> :class:`~ridelib.params.Parameter`."""
        keys = [k for k in self.provenance if group is None or k.split(".")[0] == group]
        return {k: self.parameter(k) for k in keys}

    def with_values(self, values: dict | None = None, **by_path) -> Car:
        """A copy with values replaced by path: ``car.with_values({"body.sprung_mass_kg":
        1200.0})``. Each changed value's source says so; the status is kept."""
        changes = {**(values or {}), **by_path}
        groups: dict = {}
        for path, v in changes.items():
            group, name, idx = _split_path(path)
            groups.setdefault(group, []).append((name, idx, v, path))
        if not groups:
            return self
        car = _replace_groups(self, groups)
        prov = dict(self.provenance)
        for group, items in groups.items():
            part = car._part(group)
            notes: dict = {}         # key -> what changed it (a list value: entry by entry)
            for name, _, v, path in items:
                notes.setdefault(name, []).append(
                    f" [changed to {v!r} at {path} by Car.with_values]")
            for name, changed in notes.items():
                p = prov.get(f"{group}.{name}")
                if p is not None:
                    value = part.ratio(name) if group == "gears" else getattr(part, name)
                    prov[f"{group}.{name}"] = _revised(p, value, p.source + "".join(changed))
        object.__setattr__(car, "provenance", types.MappingProxyType(prov))
        return car

    # -- derived facts, written once ----------------------------------------------------------
    @property
    def chain(self):
        """The driveline's :class:`~ridelib.car.layouts.Chain` (its DOFs and springs)."""
        return self.__dict__["_chain"]

    @property
    def front_drive(self) -> bool:
        return self.driveline.layout == "front-drive"

    @property
    def driven(self):
        """The driven axle's :class:`~ridelib.car.parts.Axle` values."""
        return self.front_axle if self.front_drive else self.rear_axle

    @property
    def other(self):
        """The axle that is not driven."""
        return self.rear_axle if self.front_drive else self.front_axle

    def driven_axle_load_n(self) -> float:
        """Static load on the driven wheels (N): the override if the car gives one, else its
        share of the sprung weight plus its unsprung weight."""
        if self.slip_damping.driven_axle_load_n is not None:
            return self.slip_damping.driven_axle_load_n
        return static_axle_load_n(self.body, self.driven, self.front_drive)

    def overall_ratio(self, gear: str) -> float:
        """Engine speed over wheel speed in ``gear``: the gear's ratio times the final drive."""
        box = self.driveline.gearbox
        return box.ratio(gear) * box.final_drive_ratio

    def engine_rpm(self, speed_kmh: float, gear: str) -> float:
        """Engine speed (rpm) at road speed ``speed_kmh`` in ``gear``: wheel speed ``v / R``
        times the gear and final-drive ratios (no slip). The one place this is computed."""
        box = self.driveline.gearbox
        wheel_rad_s = units.kmh_to_m_s(_checks.positive("speed_kmh", speed_kmh)) / \
            self.tyre.rolling_radius_m
        return float(units.rad_s_to_rpm(wheel_rad_s * box.ratio(gear) * box.final_drive_ratio))

    def road_speed_kmh(self, rpm: float, gear: str) -> float:
        """Road speed (km/h) at engine speed ``rpm`` in ``gear`` (inverse of
        :meth:`engine_rpm`)."""
        return float(_checks.positive("rpm", rpm) / self.engine_rpm(1.0, gear))

    def overrides(self) -> dict[str, float]:
        """Every labelled model-specific override, path -> value."""
        return {**{f"vehicle18.{k}": v for k, v in self.vehicle18.given().items()},
                **{f"slip_damping.{k}": v for k, v in self.slip_damping.given().items()}}

    # -- views ------------------------------------------------------------------------------
    def summary(self) -> dict:
        """The car's headline facts (for reprs, reports and the summary's ``car`` section)."""
        g = self.engine.geometry
        box = self.driveline.gearbox
        return {
            "name": self.name, "layout": self.driveline.layout,
            "cylinders": g.n_cylinders, "bore_m": g.bore_m, "stroke_m": g.stroke_m,
            "sprung_mass_kg": self.body.sprung_mass_kg, "wheelbase_m": self.body.wheelbase_m,
            "tyre_radius_m": self.tyre.rolling_radius_m,
            "gears": dict(box.gears), "final_drive_ratio": box.final_drive_ratio,
            "engaged_gear": box.engaged,
            "pressure_files_rpm": list(self.engine.trace_rpms),
            "driveline_dofs": self.chain.n_stations, "overrides": sorted(self.overrides()),
        }

    def __repr__(self):
        g = self.engine.geometry
        box = self.driveline.gearbox
        ratios = "/".join(f"{r:.3g}" for _, r in box.gears)
        return (f"Car({self.name or 'unnamed'!r}: {self.driveline.layout}, {g.n_cylinders} cyl. "
                f"{g.bore_m * 1e3:g} x {g.stroke_m * 1e3:g} mm, sprung "
                f"{self.body.sprung_mass_kg:g} kg, tyre R {self.tyre.rolling_radius_m:g} m, "
                f"gears {ratios} x {box.final_drive_ratio:g}"
                + (f", variant {self.variant!r}" if self.variant else "")
                + (f", {len(self.overrides())} model overrides" if self.overrides() else "")
                + ")")

    def _repr_html_(self):
        rows = "".join(f"<tr><td>{k}</td><td>{v}</td></tr>" for k, v in self.summary().items())
        return f"<table><caption>{self.name or 'car'}</caption>{rows}</table>"


#: The parts of a car: the compared fields of :class:`Car` (what its values are).
PARTS = tuple(f.name for f in dataclasses.fields(Car) if f.compare)
#: The parts of the seat and its occupant (the ride at the seat reads them; nothing else).
SEAT_PARTS = ("cushion", "occupant", "seat_position")


def _canonical(obj) -> str:
    """A text of ``obj``'s compared content, the same in every process: a dataclass by its
    compared fields (by name), sequences by their entries, floats exactly (``float.hex``)."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        inner = ",".join(f"{f.name}={_canonical(getattr(obj, f.name))}"
                         for f in dataclasses.fields(obj) if f.compare)
        return f"{type(obj).__name__}({inner})"
    if isinstance(obj, tuple | list):
        return "[" + ",".join(_canonical(v) for v in obj) + "]"
    if isinstance(obj, dict | types.MappingProxyType):
        return "{" + ",".join(f"{_canonical(k)}:{_canonical(v)}"
                              for k, v in sorted(obj.items(), key=lambda kv: repr(kv[0]))) + "}"
    if isinstance(obj, float):
        return obj.hex()
    if obj is None or isinstance(obj, bool | int | str):
        return repr(obj)
    if getattr(obj, "shape", None) == () and callable(getattr(obj, "item", None)):
        return _canonical(obj.item())          # a numpy scalar
    raise TypeError(f"Car.digest: no canonical text of a {type(obj).__name__}")


def _split_path(path: str):
    if not isinstance(path, str) or "." not in path:
        raise ValueError(f"a car value's path is 'group.name' (groups: {list(GROUPS)}), got "
                         f"{path!r}")
    return _parse_path(path)


@functools.lru_cache(maxsize=4096)
def _parse_path(path: str):
    # kept: a Monte Carlo sets the same hundred paths in every sample
    group, name = path.split(".", 1)
    _checks.one_of(f"group of {path!r}", group, tuple(GROUPS))
    idx = None
    if name.endswith("]") and "[" in name:
        name, _, i = name[:-1].partition("[")
        idx = int(i)
    return group, name, idx


#: A :class:`~ridelib.params.Parameter` is a plain frozen dataclass (no ``__post_init__``,
#: no slots): :func:`_revised` copies its fields instead of ``dataclasses.replace``, which
#: scans them at every call (with_values revises every value a Monte Carlo sample sets).
_PLAIN_PARAMETER = not hasattr(Parameter, "__post_init__") and not hasattr(Parameter,
                                                                           "__slots__")


def _revised(p: Parameter, value, source: str) -> Parameter:
    """``dataclasses.replace(p, value=value, source=source)``, cheaply."""
    if not (_PLAIN_PARAMETER and type(p) is Parameter):
        return dataclasses.replace(p, value=value, source=source)
    q = object.__new__(Parameter)
    q.__dict__.update(p.__dict__, value=value, source=source)
    return q


def _set(old, idx, v):
    if idx is None:
        return v
    lst = list(old)
    lst[idx] = v
    return tuple(lst)


def _replaced_part(part, group: str, items):
    """``part`` (the value of ``group``, or its already replaced copy) with ``items`` set."""
    if group == "gears":
        gears = dict(part.gears)
        for name, _, v, path in items:
            if name not in gears:
                raise ValueError(f"the car has no gear {name!r} ({path})")
            gears[name] = float(v)
        return dataclasses.replace(part, gears=tuple(gears.items()))
    if group == "driveline":
        return part.replace(**{name: v for name, _, v, _ in items})
    if part is None:
        raise ValueError(f"the car has no {group} values (e.g. no cycle model)")
    kw = {}
    for name, idx, v, path in items:
        if not hasattr(part, name) or name.startswith("_"):
            raise ValueError(f"the car has no value {path!r}")
        kw[name] = _set(kw.get(name, getattr(part, name)), idx, v)
    return dataclasses.replace(part, **kw)


#: The groups that are a field of the car's engine or driveline, and which field.
_ENGINE_FIELDS = {"geometry": "geometry", "cycle": "cycle"}
_DRIVELINE_FIELDS = {"driveline": "values", "gearbox": "gearbox", "gears": "gearbox",
                     "damping": "damping"}


def _replace_groups(car: Car, groups: dict) -> Car:
    """``car`` with the items of every group replaced, made (and checked) once."""
    engine, drive, own = {}, {}, {}
    for group, items in groups.items():
        where, field = ((engine, _ENGINE_FIELDS[group]) if group in _ENGINE_FIELDS else
                        (drive, _DRIVELINE_FIELDS[group]) if group in _DRIVELINE_FIELDS else
                        (own, group))
        where[field] = _replaced_part(where.get(field, car._part(group)), group, items)
    if engine:
        own["engine"] = dataclasses.replace(car.engine, **engine)
    if drive:
        own["driveline"] = dataclasses.replace(car.driveline, **drive)
    return dataclasses.replace(car, **own)
