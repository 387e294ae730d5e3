"""ddh - direct-driven hydraulics from Python.

A thin layer over libddh (the C library the `ddh` command is built on), through cffi:

    import ddh
    m = ddh.load("models/prototype2.yaml", set={"payload.mass": "200 kg"})
    r = m.simulate(every="1 ms")
    r["line_b.p_Pa"], r.time, r.summary, r.energy

Every number is SI, as in the CSV (channel "line_b.p_Pa" is in Pa); a value given as a
string carries its unit ("200 kg", "1 ms", "500 rpm"). Failures raise ddh.Error with
ddh's own message (file:line, key, value and the allowed range). docs/python.md has the
whole interface.
"""

import itertools
import json
import math
import os
import threading

import numpy as np

from ._lib import ffi, lib, library_path

__all__ = [
    "Error", "Model", "Result", "Session", "load", "params", "types", "inputs", "sweep",
    "leakage", "energy", "size", "size_machine", "compare", "thermal", "quantity",
    "library_path", "__version__",
]

__version__ = ffi.string(lib.ddh_version()).decode()


class Error(Exception):
    """A ddh call failed.

    ``status`` is the status's name ("DDH_ERR_KEY", "DDH_ERR_RANGE", ...), ``code`` its
    number, and the message is ddh's: it names the file and line, the key, the value and
    the allowed range where they apply."""

    def __init__(self, code, message):
        self.code = int(code)
        try:
            self.status = ffi.string(ffi.cast("ddh_status", self.code))
        except (TypeError, ValueError):
            self.status = str(self.code)
        self.message = message
        super().__init__(message)


def _str(p):
    return None if p == ffi.NULL else ffi.string(p).decode("utf-8", "replace")


def _check(status, err=None, what=None):
    if status != lib.DDH_OK:
        msg = _str(err.msg) if err is not None else ""
        if not msg:
            msg = _str(lib.ddh_status_string(status))
        raise Error(status, f"{what}: {msg}" if what else msg)


def _cstrings(items):
    """A const char *[] of the strings, and what keeps them alive."""
    keep = [ffi.new("char[]", s.encode()) for s in items]
    return ffi.new("const char *[]", keep or [ffi.NULL]), keep


def quantity(value, si_unit=""):
    """A value in SI: a number is taken as SI already; a string carries its unit
    (``quantity("500 rpm", "rad/s")`` is 52.36)."""
    if isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{value!r}: a number or a quantity string, not a truth value")
    if isinstance(value, (int, float, np.integer, np.floating)):
        return float(value)
    if isinstance(value, str):
        out = ffi.new("double *")
        err = ffi.new("ddh_error *")
        _check(lib.ddh_parse_quantity(value.encode(), si_unit.encode(), out, err), err)
        return out[0]
    raise TypeError(f"{value!r}: a number (SI) or a string with its unit, e.g. \"1 ms\"")


def _set_text(key, value):
    """One override, as `ddh --set` takes it."""
    if isinstance(value, str):
        text = value
    elif isinstance(value, (list, tuple)):  # a table: [[0 s, 0 rpm], [1 s, 500 rpm]]
        def item(v):
            if isinstance(v, (list, tuple)):
                return "[" + ", ".join(item(x) for x in v) + "]"
            return v if isinstance(v, str) else repr(float(v))
        text = item(value)
    else:
        text = repr(float(value))
    return f"{key}={text}"


def _sets(sets):
    if sets is None:
        return []
    if isinstance(sets, dict):
        return [_set_text(k, v) for k, v in sets.items()]
    return [str(s) for s in sets]  # already "NAME.KEY=VALUE"


def _run_opts(every=None, rtol=None, t_end=None, max_step=None):
    o = ffi.new("ddh_run_opts *")
    o.every = quantity(every, "s") if every is not None else 0.0
    o.rtol = float(rtol) if rtol is not None else 0.0
    o.t_end = quantity(t_end, "s") if t_end is not None else 0.0
    o.max_step = quantity(max_step, "s") if max_step is not None else 0.0
    return o


class _Owner:
    """A compiled model's C memory, freed when its Model is gone and the last simulation
    data made of it is freed: libddh's data must not outlive its model, and Python's
    collector finalizes the objects of a reference cycle in any order."""

    __slots__ = ("ptr", "users", "dead")

    def __init__(self, ptr):
        self.ptr, self.users, self.dead = ptr, 0, False

    def release(self):
        if self.dead and self.users == 0 and self.ptr is not None:
            lib.ddh_model_free(self.ptr)
            self.ptr = None


class _Data:
    """One simulation's data (ddh_data), holding its model's owner."""

    __slots__ = ("ptr", "owner")

    def __init__(self, owner):
        d = ffi.new("ddh_data **")
        err = ffi.new("ddh_error *")
        _check(lib.ddh_data_create(owner.ptr, d, err), err)
        self.ptr, self.owner = d[0], owner
        owner.users += 1

    def free(self):
        if self.ptr is not None:
            lib.ddh_data_free(self.ptr)
            self.ptr = None
            self.owner.users -= 1
            self.owner.release()

    def __del__(self):
        try:
            self.free()
        except Exception:  # the interpreter is shutting down
            pass


def _summary(m, d):
    s = lib.ddh_summary_json_string(m, d)
    if s == ffi.NULL:
        raise Error(lib.DDH_ERR_NOMEM, "the run's summary could not be made")
    try:
        return json.loads(ffi.string(s).decode("utf-8", "replace"))
    finally:
        lib.ddh_free(s)


def _energy(m, d):
    e = ffi.new("ddh_energy *")
    _check(lib.ddh_energy_get(m, d, e))
    out = {k: getattr(e, k) for k in (
        "electrical_in", "regenerated", "shaft", "hydraulic", "potential_change",
        "stored_change", "boundary", "losses", "residual", "fuel")}
    out["items"] = {
        _str(lib.ddh_energy_item_name(m, i)): {
            "kind": _str(lib.ddh_energy_item_kind(m, i)),
            "value": lib.ddh_energy_item_value(m, d, i)}
        for i in range(lib.ddh_energy_item_count(m))}
    return out


def _solver(d):
    s = ffi.new("ddh_solver_stats *")
    _check(lib.ddh_solver_stats_get(d, s))
    out = {k: getattr(s, k) for k in (
        "steps", "rhs_evals", "jac_evals", "lin_rhs_evals", "err_test_fails",
        "nonlin_fails", "events", "reinits", "wall_s", "fixed_step")}
    out["method"] = _str(lib.ddh_method_name(s.method))
    return out


class Model:
    """A compiled model: immutable, SI, shared by any number of simulations (and threads).
    Made by ddh.load()."""

    def __init__(self, path, set=None):
        self.path = os.fspath(path)
        self.sets = _sets(set)
        arr, keep = _cstrings(self.sets)
        out = ffi.new("ddh_model **")
        err = ffi.new("ddh_error *")
        _check(lib.ddh_model_load(self.path.encode(), arr, len(self.sets), out, err), err)
        del keep
        self._own = _Owner(out[0])
        self._m = m = out[0]
        self.channels = [_str(lib.ddh_output_name(m, i)) for i in range(lib.ddh_output_count(m))]
        self.units = {c: _str(lib.ddh_output_unit(m, i)) for i, c in enumerate(self.channels)}

    # --- what the model is ---
    @property
    def name(self):
        return _str(lib.ddh_model_name(self._m))

    @property
    def description(self):
        return _str(lib.ddh_model_description(self._m))

    @property
    def duration(self):
        """The scenario's duration [s]."""
        return lib.ddh_model_duration(self._m)

    @property
    def nodes(self):
        """{name: domain} of every node ("hydraulic", "dc", "rotational", "thermal")."""
        m = self._m
        return {_str(lib.ddh_model_node_name(m, i)): _str(lib.ddh_model_node_domain(m, i))
                for i in range(lib.ddh_model_node_count(m))}

    @property
    def components(self):
        """{name: type} of every component."""
        m = self._m
        return {_str(lib.ddh_model_component_name(m, i)): _str(lib.ddh_model_component_type(m, i))
                for i in range(lib.ddh_model_component_count(m))}

    def param(self, key):
        """A compiled parameter in SI: ``m.param("payload.mass")``."""
        v = ffi.new("double *")
        if lib.ddh_model_param(self._m, key.encode(), v) != lib.DDH_OK:
            raise KeyError(f"{key}: no such parameter of {self.path}")
        return v[0]

    def param_unit(self, key):
        """The SI unit of a parameter ("Pa", "m3", "" for a pure number)."""
        u = lib.ddh_model_param_unit(self._m, key.encode())
        if u == ffi.NULL:
            raise KeyError(f"{key}: no such parameter of {self.path}")
        return _str(u)

    def check(self):
        """What `ddh check` reports, as a dict: the netlist (nodes with their domains,
        components with their types and zones), states, output channels, zones and the
        Jacobian's structure. Loading already validated the model; this never fails."""
        m = self._m
        st = lib.ddh_model_structure(m)
        return {
            "name": self.name, "description": self.description, "duration_s": self.duration,
            "nodes": self.nodes,
            "components": {
                _str(lib.ddh_model_component_name(m, i)): {
                    "type": _str(lib.ddh_model_component_type(m, i)),
                    "zone": lib.ddh_component_zone(m, i)}
                for i in range(lib.ddh_model_component_count(m))},
            "zones": lib.ddh_zone_count(m),
            "states": lib.ddh_model_state_count(m),
            "outputs": len(self.channels),
            "structure": {k: getattr(st, k) for k in
                          ("states", "entries", "groups", "blocks", "largest_block")},
        }

    # --- running it ---
    def simulate(self, every=None, rtol=None, t_end=None, max_step=None):
        """Run the scenario; a Result with every output channel sampled every `every`
        (default: the model's scenario.output_interval) and at the end."""
        m = self._m
        o = _run_opts(every, rtol, t_end, max_step)
        data = _Data(self._own)
        d = data.ptr
        samples = ffi.new("ddh_samples *")
        err = ffi.new("ddh_error *")
        try:
            st = lib.ddh_simulate(m, d, o, lib.ddh_samples_store, samples, err)
            if st != lib.DDH_OK and samples.failed:
                raise Error(lib.DDH_ERR_NOMEM, "out of memory keeping the samples")
            _check(st, err)
            ncol = len(self.channels) + 1
            n = samples.rows
            table = np.frombuffer(ffi.buffer(samples.y, n * ncol * 8), dtype=np.float64)
            table = table.reshape(n, ncol).copy()
            return Result(self, table, _summary(m, d), _energy(m, d), _solver(d))
        finally:
            lib.ddh_samples_free(samples)
            data.free()

    def start(self, every=None, rtol=None, t_end=None, max_step=None):
        """A Session at t = 0, to be advanced step by step (co-simulation, control
        design)."""
        return Session(self, _run_opts(every, rtol, t_end, max_step))

    # --- the analyses ---
    def leakage(self, **kw):
        """ddh.leakage(self, ...)."""
        return leakage(self, **kw)

    def energy(self, **kw):
        """ddh.energy(self, ...)."""
        return energy(self, **kw)

    def size(self, **kw):
        """ddh.size(self, ...)."""
        return size(self, **kw)

    def thermal(self, **kw):
        """ddh.thermal(self, ...)."""
        return thermal(self, **kw)

    def __del__(self):
        own = getattr(self, "_own", None)
        if own is not None:
            try:
                own.dead = True
                own.release()
            except Exception:  # the interpreter is shutting down
                pass

    def __repr__(self):
        return f"<ddh.Model {self.path!r}: {len(self.nodes)} nodes, " \
               f"{len(self.components)} components, {len(self.channels)} outputs>"


def load(path, set=None):
    """Load and compile a model file, with overrides: ``set={"payload.mass": "200 kg"}``
    (or a list of "NAME.KEY=VALUE" strings, as `ddh --set` takes them). Raises ddh.Error
    with file:line, key, value and range when the file or an override is wrong."""
    return Model(path, set)


class Result:
    """A finished run: its channels as NumPy arrays by their CSV names
    (``r["cylinder.position_m"]``, ``r.time``), ``r.summary`` (the JSON summary as a
    dict), ``r.energy`` (the ledger [J], with its items) and ``r.solver``."""

    def __init__(self, model, table, summary, energy, solver):
        table.flags.writeable = False
        self._table = table
        self._index = {c: i + 1 for i, c in enumerate(model.channels)}
        self._index["time_s"] = 0
        self.channels = list(model.channels)
        self.units = dict(model.units)
        self.summary = summary
        self.energy = energy
        self.solver = solver

    @property
    def time(self):
        """The sample times [s]."""
        return self._table[:, 0]

    @property
    def table(self):
        """All samples as one array: rows x (1 + channels), time first (as the CSV)."""
        return self._table

    def __getitem__(self, name):
        try:
            return self._table[:, self._index[name]]
        except KeyError:
            raise KeyError(f"{name}: no such channel (see Result.channels)") from None

    def __contains__(self, name):
        return name in self._index

    def keys(self):
        return ["time_s"] + self.channels

    def __len__(self):
        return self._table.shape[0]

    def to_pandas(self):
        """A pandas DataFrame: time_s, then one column per channel (pandas must be
        installed: Debian's python3-pandas)."""
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError("Result.to_pandas needs pandas (apt-get install python3-pandas)") from e
        return pd.DataFrame(self._table, columns=self.keys())

    def __repr__(self):
        t = self.time
        return f"<ddh.Result {len(self)} samples x {len(self.channels)} channels, " \
               f"t = {t[0] if len(t) else 0:g} .. {t[-1] if len(t) else 0:g} s>"


class Session:
    """A simulation advanced step by step: ``s = m.start(); s.set_input("motor.speed_ref",
    w); s.advance(t); s.get("line_b.p_Pa")``; snapshots with ``s.snapshot()`` and
    ``s.restore(state)``."""

    def __init__(self, model, opts):
        self.model = model
        self._m = model._m
        self._data = _Data(model._own)
        self._d = self._data.ptr
        self._opts = opts
        err = ffi.new("ddh_error *")
        _check(lib.ddh_reset(self._m, self._d, opts, err), err)
        self._y = ffi.new("double[]", max(1, len(model.channels)))
        self._index = {c: i for i, c in enumerate(model.channels)}

    @property
    def time(self):
        return lib.ddh_time(self._d)

    def advance(self, t):
        """Integrate to time t [s] (or a string with its unit), at or after the present."""
        t = quantity(t, "s")
        now = self.time
        if t < now - 1e-12 * max(1.0, abs(now)):
            raise Error(lib.DDH_ERR_ARG, f"advance to {t:g} s: the session is at {now:g} s "
                        "already (restore a snapshot, or reset, to go back)")
        err = ffi.new("ddh_error *")
        _check(lib.ddh_advance(self._m, self._d, t, err), err)
        return self

    def reset(self):
        """Back to t = 0."""
        err = ffi.new("ddh_error *")
        _check(lib.ddh_reset(self._m, self._d, self._opts, err), err)
        return self

    def set_input(self, key, value):
        """Set an input ("motor.speed_ref", "motor.torque_ref", a drive's "axis.position_ref",
        ...; `ddh params TYPE` lists each type's) in SI or as a string with its unit;
        NaN hands it back to the scenario."""
        v = float("nan") if value is None else self._input_value(key, value)
        if lib.ddh_set_input(self._m, self._d, key.encode(), v) != lib.DDH_OK:
            raise Error(lib.DDH_ERR_KEY, f"{key}: not an input of {self.model.path} "
                        "(ddh.inputs(TYPE) lists a component type's inputs)")
        return self

    def _input_value(self, key, value):
        if not isinstance(value, str):
            return quantity(value)
        owner, _, k = key.partition(".")
        ci = lib.ddh_model_component_index(self._m, owner.encode())
        if ci >= 0:
            t = lib.ddh_type_index(lib.ddh_model_component_type(self._m, ci))
            for i in _inputs_info(t):
                if i["key"] == k:
                    return quantity(value, i["si_unit"])
        raise Error(lib.DDH_ERR_KEY, f"{key}: not an input of {self.model.path}")

    def outputs(self):
        """Every output channel now, {name: value}."""
        _check(lib.ddh_outputs(self._m, self._d, self._y))
        return {c: self._y[i] for c, i in self._index.items()}

    def get(self, name):
        """One output channel now ("line_b.p_Pa")."""
        i = self._index.get(name)
        if i is None:
            if name == "time_s":
                return self.time
            raise KeyError(f"{name}: no such channel (see Model.channels)")
        _check(lib.ddh_outputs(self._m, self._d, self._y))
        return self._y[i]

    def snapshot(self):
        """The whole state of the simulation, as bytes (restore() takes them back, into
        this session or another of the same model)."""
        n = lib.ddh_state_size(self._m)
        buf = ffi.new("char[]", n)
        _check(lib.ddh_state_save(self._m, self._d, buf, n))
        return bytes(ffi.buffer(buf, n))

    def restore(self, state):
        err = ffi.new("ddh_error *")
        b = ffi.from_buffer(state)
        _check(lib.ddh_state_restore(self._m, self._d, b, len(state), err), err)
        return self

    @property
    def summary(self):
        return _summary(self._m, self._d)

    @property
    def energy(self):
        return _energy(self._m, self._d)

    def __repr__(self):
        return f"<ddh.Session {self.model.path!r} at t = {self.time:g} s>"


# --- the parameter tables ---
def types():
    """Every component and section type ddh knows: {name: summary}."""
    out = {}
    i = 0
    while True:
        n = lib.ddh_type_name(i)
        if n == ffi.NULL:
            return out
        out[_str(n)] = _str(lib.ddh_type_summary(i))
        i += 1


def _type(name):
    t = lib.ddh_type_index(name.encode())
    if t < 0:
        raise Error(lib.DDH_ERR_KEY, f"{name}: no such type (ddh.types() lists them)")
    return t


def params(type_name):
    """The parameters of a component or section type, as `ddh params TYPE` lists them:
    [{name, kind, unit, si_unit, default, min, max, required, doc}], default/min/max in
    the display unit (NaN: none)."""
    t = _type(type_name)
    n = lib.ddh_type_param_count(t)
    shown = [ffi.new("double[]", max(n, 1)) for _ in range(3)]
    _check(lib.ddh_type_params_shown(t, shown[0], shown[1], shown[2], n))
    out = []
    for i in range(n):
        p = ffi.new("ddh_param_info *")
        _check(lib.ddh_type_param(t, i, p))
        out.append({
            "name": _str(p.name), "kind": _str(p.kind), "unit": _str(p.unit),
            "si_unit": _str(p.si_unit), "default": shown[0][i], "min": shown[1][i],
            "max": shown[2][i], "min_open": bool(p.min_open), "max_open": bool(p.max_open),
            "required": bool(p.required), "doc": _str(p.doc)})
    return out


def _inputs_info(t):
    out = []
    for i in range(lib.ddh_type_input_count(t)):
        p = ffi.new("ddh_input_info *")
        _check(lib.ddh_type_input(t, i, p))
        out.append({"key": _str(p.key), "variable": _str(p.variable),
                    "si_unit": _str(p.si_unit), "doc": _str(p.doc), "when": _str(p.when)})
    return out


def inputs(type_name):
    """The inputs a component type takes while it runs (Session.set_input):
    [{key, variable, si_unit, doc, when}]."""
    return _inputs_info(_type(type_name))


# --- sweeps ---
def _vary_values(model, key, spec):
    unit = model.param_unit(key)
    if isinstance(spec, str):  # "A:B:N", as `ddh sweep --vary KEY=A:B:N`
        parts = spec.split(":")
        if len(parts) != 3:
            raise Error(lib.DDH_ERR_ARG, f"vary {key}={spec!r}: expected A:B:N, e.g. 100kg:200kg:5")
        a, b = quantity(parts[0], unit), quantity(parts[1], unit)
        try:
            n = int(parts[2])
        except ValueError:
            n = 0
        if n < 1:
            raise Error(lib.DDH_ERR_ARG, f"vary {key}={spec!r}: N must be a whole number >= 1")
        return list(np.linspace(a, b, n)) if n > 1 else [a]
    return [quantity(v, unit) for v in spec]


def sweep(model, vary, jobs=None, cylinder=None):
    """Run the model over every combination of the varied parameters, on `jobs` threads
    (default: the processors), as `ddh sweep` does: ``vary={"payload.mass": "100kg:200kg:5",
    "acc_b.precharge": ["0.5 MPa", "0.8 MPa"]}``.

    Returns a NumPy structured array, one record per run, with the CLI's columns: run, the
    varied keys (SI), status ("ok"/"failed"), final_position_m, max_position_m, each node's
    NODE.p_min_Pa / NODE.p_max_Pa (w, v, T for other domains), electrical_in_J,
    regenerated_J, losses_J, potential_change_J, residual_J, steps, wall_s, error."""
    if not isinstance(model, Model):
        model = load(model)
    keys = list(vary)
    grid = list(itertools.product(*[_vary_values(model, k, vary[k]) for k in keys]))
    m = model._m
    nodes = []
    for i in range(lib.ddh_model_node_count(m)):
        sym, unit = ffi.new("const char **"), ffi.new("const char **")
        lib.ddh_model_node_quantity(m, i, sym, unit)
        nodes.append((_str(lib.ddh_model_node_name(m, i)), _str(sym[0]), _str(unit[0])))
    fields = [("run", np.int64)] + [(k, np.float64) for k in keys] + [
        ("status", "U6"), ("final_position_m", np.float64), ("max_position_m", np.float64)]
    for n, s, u in nodes:
        fields += [(f"{n}.{s}_min_{u}", np.float64), (f"{n}.{s}_max_{u}", np.float64)]
    fields += [(f, np.float64) for f in ("electrical_in_J", "regenerated_J", "losses_J",
                                         "potential_change_J", "residual_J")]
    fields += [("steps", np.int64), ("wall_s", np.float64), ("error", object)]
    out = np.zeros(len(grid), dtype=fields)
    nan_fields = [f for f, t in fields if t is np.float64 and f not in keys]
    for f in nan_fields:
        out[f] = math.nan
    out["error"] = ""
    out["run"] = np.arange(len(grid))
    for j, k in enumerate(keys):
        out[k] = [p[j] for p in grid]
    jobs = jobs or os.cpu_count() or 1
    lock = threading.Lock()
    next_run = itertools.count()
    failures = []
    cyl = cylinder.encode() if cylinder else None

    def worker():
        spec = ffi.new("ddh_spec **")
        err = ffi.new("ddh_error *")
        if lib.ddh_spec_load(model.path.encode(), spec, err) != lib.DDH_OK:
            with lock:
                failures.append(Error(err.status, _str(err.msg)))
            return
        spec = spec[0]
        r = ffi.new("ddh_sweep_result *")
        cname = ffi.new("char[]", cyl) if cyl else ffi.NULL
        try:
            while True:
                with lock:
                    i = next(next_run)
                if i >= len(grid):
                    return
                sets = model.sets + [f"{k}={v!r}" for k, v in zip(keys, grid[i])]
                arr, keep = _cstrings(sets)
                lib.ddh_sweep_point_cylinder(spec, arr, len(sets), cname, r)
                del keep
                rec = out[i]
                if r.ok:
                    rec["status"] = "ok"
                    rec["final_position_m"] = r.final_position
                    rec["max_position_m"] = r.max_position
                    for j, (n, s, u) in enumerate(nodes[:r.nnodes]):
                        rec[f"{n}.{s}_min_{u}"] = r.p_min[j]
                        rec[f"{n}.{s}_max_{u}"] = r.p_max[j]
                    e = r.energy
                    rec["electrical_in_J"] = e.electrical_in
                    rec["regenerated_J"] = e.regenerated
                    rec["losses_J"] = e.losses
                    rec["potential_change_J"] = e.potential_change
                    rec["residual_J"] = e.residual
                    rec["steps"] = r.steps
                    rec["wall_s"] = r.wall_s
                else:
                    rec["status"] = "failed"
                    rec["error"] = _str(r.error)
        finally:
            lib.ddh_sweep_result_free(r)
            lib.ddh_spec_free(spec)

    threads = [threading.Thread(target=worker) for _ in range(min(jobs, max(len(grid), 1)))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if failures:
        raise failures[0]
    return out


# --- the analyses ---
def _cylinder_arg(cylinder):
    return ffi.new("char[]", cylinder.encode()) if cylinder else ffi.NULL


def leakage(model, eta=0.9, simulate=False, cycles=5, max_over="5 s", cylinder=None):
    """Where to connect the pumps' leakage lines (the paper's Cases I-IV), as `ddh leakage`:
    the analytic volume balances at volumetric efficiency eta and, with simulate=True, each
    case simulated over `cycles` repetitions of the scenario against the drain limits.
    Returns {"geometry": {...}, "eta_v": eta, "cases": {"I": {...}, ...}}."""
    if not isinstance(model, Model):
        model = load(model)
    m = model._m
    t = ffi.new("ddh_ddh_topology *")
    err = ffi.new("ddh_error *")
    cname = _cylinder_arg(cylinder)
    _check(lib.ddh_ddh_find_cylinder(m, cname, t, err), err)
    comp = lambda i: _str(lib.ddh_model_component_name(m, i))  # noqa: E731
    node = lambda i: _str(lib.ddh_model_node_name(m, i))  # noqa: E731
    out = {"geometry": {"cylinder": comp(t.cylinder), "stroke_m": t.stroke, "A1_m2": t.a1,
                        "R_A": t.ra, "R_Q": t.rq, "p1": comp(t.p1), "p2": comp(t.p2),
                        "line_a": node(t.node_a), "line_b": node(t.node_b)},
           "eta_v": eta, "cases": {}}
    sets, keep = _cstrings(model.sets)
    for k in range(len(lib.ddh_leakage_case_name)):
        name = _str(lib.ddh_leakage_case_name[k])
        v = lib.ddh_leakage_analytic(t, k, eta)
        drains = lib.ddh_leakage_case_drain[k]
        case = {"drains": {"p1": "line_a" if drains[0] == 0 else "line_b",
                           "p2": "line_a" if drains[1] == 0 else "line_b"},
                "dV_up_m3": v.up, "dV_down_m3": v.down, "dV_total_m3": v.total}
        if simulate:
            run = ffi.new("ddh_leakage_run *")
            _check(lib.ddh_leakage_simulate_unit(model.path.encode(), sets, len(model.sets), cname,
                                                 k, int(cycles), quantity(max_over, "s"), run, err),
                   err)
            pumps = {}
            for j, pn in enumerate(("p1", "p2")):
                p = run.pump[j]
                pumps[pn] = {"p_peak_Pa": p.p_peak, "p_mean_Pa": p.p_mean,
                             "time_above_limit_s": p.t_above,
                             "time_above_short_limit_s": p.t_above_short,
                             "longest_above_limit_s": p.t_above_longest,
                             "limit_Pa": p.limit, "short_limit_Pa": p.limit_short}
            case["simulated"] = {
                "pumps": pumps, "drift_a_Pa": run.drift_a, "drift_b_Pa": run.drift_b,
                "dv_up_m3": run.dv_up, "dv_down_m3": run.dv_down, "cycles": run.cycles,
                "drift_a_per_cycle_Pa": [run.drift_a_cycle[c] for c in range(run.cycles)],
                "drift_b_per_cycle_Pa": [run.drift_b_cycle[c] for c in range(run.cycles)],
                "stable": {1: True, 0: False}.get(run.stable), "ok": bool(run.ok),
                "reason": _str(run.reason)}
        out["cases"][name] = case
    del keep
    return out


def _groups(values):
    return {_str(lib.ddh_loss_group_name[g]): values[g] for g in range(lib.DDH_LOSS_GROUPS)}


def energy(model, cylinder=None, threshold="1 mm/s", machine=False, every=None, rtol=None):
    """The energy audit (the paper's section 6), as `ddh energy`: per phase (lift, lower,
    hold, total) the electrical, mechanical (eq 28), hydraulic (eq 29) and potential
    (eq 27) energies, the losses by group and the efficiencies; with machine=True the
    whole machine's ledger (zones, bus, battery, fuel, reuse of regenerated energy)."""
    if not isinstance(model, Model):
        model = load(model)
    m = model._m
    o = _run_opts(every, rtol)
    err = ffi.new("ddh_error *")
    if machine:
        a = ffi.new("ddh_machine_audit *")
        _check(lib.ddh_machine_audit_simulate(m, o, a, err), err)
        try:
            zones = []
            for z in range(a.nzones):
                zz = a.zone[z]
                zones.append({
                    "cylinder": _str(lib.ddh_model_component_name(m, zz.cylinder))
                    if zz.cylinder >= 0 else None,
                    "dc_in_J": zz.dc_in, "dc_out_J": zz.dc_out, "losses_J": _groups(zz.loss),
                    "stored_J": zz.stored})
            return {"duration_s": a.duration, "interval_s": a.interval, "zones": zones,
                    "electrical_J": a.electrical, "taken_back_J": a.taken_back,
                    "fuel_J": a.fuel, "fuel_kg": a.fuel_mass, "fuel_m3": a.fuel_volume,
                    "bus_losses_J": _groups(a.bus_loss), "bus_stored_J": a.bus_stored,
                    "mechanisms_stored_J": a.mech_stored,
                    "mechanisms_boundary_J": a.mech_boundary,
                    "soc_start": a.soc0, "soc_end": a.soc1, "regenerated_J": a.regenerated,
                    "reused_J": a.reused, "retaken_J": a.retaken, "supplied_J": a.supplied,
                    "residual_J": a.residual}
        finally:
            lib.ddh_machine_audit_free(a)
    a = ffi.new("ddh_audit *")
    _check(lib.ddh_audit_simulate_zone(m, o, quantity(threshold, "m/s"),
                                       _cylinder_arg(cylinder), a, err), err)
    phases = {}
    for p in range(lib.DDH_PHASES):
        ph = a.ph[p]
        phases[_str(lib.ddh_phase_name[p])] = {
            "duration_s": ph.duration, "travel_m": ph.travel,
            "E_electrical_J": ph.e_electrical, "E_dc_in_J": ph.e_dc_in, "E_regen_J": ph.e_regen,
            "E_mech_J": ph.e_mech, "E_hydr_J": ph.e_hydr, "E_pot_J": ph.e_pot,
            "losses_J": _groups(ph.loss), "stored_J": ph.other,
            "efficiency_total": ph.eff_total, "efficiency_machine": ph.eff_machine,
            "efficiency_hydromechanical": ph.eff_hydromech}
    return {"cylinder": _str(lib.ddh_model_component_name(m, a.cylinder)),
            "zone": a.zone, "phases": phases}


def thermal(model, cycles=2000, hours=None, rate="1 K/h", limit="60 degC", ambient=None,
            conductance=None, heat_capacity=None):
    """The duty cycle's thermal equilibrium, as `ddh thermal`: the scenario repeated until no
    thermal node changes faster than `rate`, or `cycles` or `hours` run out. Returns the
    equilibrium per thermal node (K), the time to 95 % of each rise, the mean loss power,
    the heat into the oil, the cooling power that holds the oil at `limit`, and `trace`:
    the temperatures at t = 0 and at every cycle's end (a NumPy array, cycles + 1 rows).
    A model without a thermal network gets the lumped estimate (`method` "lumped"): its oil
    through `conductance` (default 3 W/K) to `ambient` (20 degC)."""
    if not isinstance(model, Model):
        model = load(model)
    o = ffi.new("ddh_thermal_opts *")
    o.max_cycles = int(cycles)
    o.max_time = quantity(hours, "s") if hours is not None else 0.0
    o.rate = quantity(rate, "K/s")
    o.limit = quantity(limit, "K")
    o.ambient = quantity(ambient, "K") if ambient is not None else 0.0
    o.conductance = quantity(conductance, "W/K") if conductance is not None else 0.0
    o.heat_capacity = quantity(heat_capacity, "J/K") if heat_capacity is not None else 0.0
    r = ffi.new("ddh_thermal_result *")
    err = ffi.new("ddh_error *")
    sets, keep = _cstrings(model.sets)
    _check(lib.ddh_thermal_simulate(model.path.encode(), sets, len(model.sets), o, r, err), err)
    del keep
    try:
        nodes = {}
        for j in range(r.nnodes):
            nd = r.node[j]
            nodes[_str(nd.name)] = {"start_K": nd.t_start, "end_K": nd.t_end,
                                    "equilibrium_K": nd.t_eq,
                                    "t95_s": None if math.isnan(nd.t95) else nd.t95}
        n = (r.cycles + 1) * r.nnodes
        trace = np.frombuffer(ffi.buffer(r.trace, n * 8), dtype=np.float64).copy()
        return {"cycle_s": r.cycle, "cycles": r.cycles, "time_s": r.time,
                "settled": bool(r.settled), "ambient_K": r.ambient,
                "loss_power_W": r.loss_power, "oil_heat_W": r.oil_heat,
                "oil": _str(r.node[r.oil].name) if r.oil >= 0 else None,
                "limit_K": r.limit, "cooling_W": r.cooling, "nodes": nodes,
                "method": "lumped" if r.method else "transient", "runs": r.runs,
                "trace": trace.reshape(r.cycles + 1, r.nnodes)}
    finally:
        lib.ddh_thermal_result_free(r)


def _catalog(catalog):
    """the pump catalog given (or the shipped data/pumps.yaml) loaded: its pumps and their
    count; the caller frees the pumps with lib.ddh_free"""
    if catalog is None:
        here = os.path.dirname(os.path.abspath(__file__))
        for c in (os.path.join(here, "data", "pumps.yaml"),
                  os.path.join(os.path.dirname(os.path.dirname(here)), "data", "pumps.yaml")):
            if os.path.exists(c):
                catalog = c
                break
        else:
            raise Error(lib.DDH_ERR_IO, "no pump catalog found: give catalog=PATH")
    cat = ffi.new("ddh_catalog_pump **")
    ncat = ffi.new("int *")
    err = ffi.new("ddh_error *")
    _check(lib.ddh_catalog_load(os.fspath(catalog).encode(), cat, ncat, err), err)
    return cat[0], ncat[0]


def _cycle(m, c):
    """a ddh_cycle as a dict (energies in J, powers in W; a swing's figures in rad)"""
    name = lambda i: _str(lib.ddh_model_component_name(m, i))
    acts = {}
    for k in range(c.ncyl):
        a = c.cyl[k]
        acts[name(a.cylinder)] = {
            "rotary": bool(a.rotary), "stroke": a.stroke, "took_J": a.took,
            "returned_J": a.returned, "peak_power_W": a.peak_power, "peak_speed": a.peak_speed,
            "reference_speed": a.ref_speed, "position_min": a.pos_min, "position_max": a.pos_max,
            "error_max": a.err_max, "error_rms": a.err_rms}
    motors = {name(c.motor[k].motor): {"peak_torque_Nm": c.motor[k].peak_torque,
                                       "rms_torque_Nm": c.motor[k].rms_torque,
                                       "peak_speed_rad_s": c.motor[k].peak_speed,
                                       "peak_power_W": c.motor[k].peak_power}
              for k in range(c.nmotor)}
    return {
        "duration_s": c.duration, "source_J": c.source, "delivered_J": c.delivered,
        "fuel_J": c.fuel, "fuel_volume_m3": c.fuel_volume, "electrical_in_J": c.electrical_in,
        "regenerated_J": c.regenerated, "peak_source_power_W": c.peak_source_power,
        "potential_change_J": c.potential, "stored_change_J": c.stored,
        "boundary_J": c.boundary, "residual_J": c.residual,
        "losses_J": {_str(lib.ddh_loss_group_name[g]): c.loss[g]
                     for g in range(lib.DDH_LOSS_GROUPS)},
        "actuators": acts, "motors": motors,
        "time_s": np.array([c.t[i] for i in range(c.nt)]),
        "source_J_t": np.array([c.source_t[i] for i in range(c.nt)]),
        "demand_W_t": np.array([c.demand_t[i] for i in range(c.nt)])}


def compare(a, b, every=None, rtol=None):
    """Two machines on their work cycles, as `ddh compare A B --json`: for each ("a", "b")
    the energy from its sources, what it delivered, the losses by group, per actuator the
    work it took and returned and its tracking errors, per motor its peaks; and the saving
    of b against a in %, at the sources and at the prime movers (docs/compare.md)."""
    sides = []
    for model in (a, b):
        if not isinstance(model, Model):
            model = load(model)
        c = ffi.new("ddh_cycle *")
        err = ffi.new("ddh_error *")
        _check(lib.ddh_cycle_run(model._m, _run_opts(every=every, rtol=rtol), c, err), err)
        try:
            sides.append(_cycle(model._m, c))
        finally:
            lib.ddh_cycle_free(c)
    sa, sb = sides
    pct = lambda x, y: 100.0 * (x - y) / x if x > 0 else math.nan
    return {"a": sa, "b": sb, "saving_percent": pct(sa["source_J"], sb["source_J"]),
            "saving_delivered_percent": pct(sa["delivered_J"], sb["delivered_J"])}


def size_machine(model, catalog=None, shift="8 h", battery_window=0.8, supercap_low=0.5,
                 line_a=("0.18 MPa", "0.38 MPa"), line_b=("0.93 MPa", "1.0 MPa"), index=1.4,
                 eta_hm=None, same_series=False):
    """A whole machine sized from its work cycle, as `ddh size --machine`: per cylinder
    a DDH unit (ddh.size at the largest speed its reference asks for, accumulators for the
    travel it uses, in the bands its unit ran in; line_a/line_b for a cylinder without
    one), per motor its peaks against its ratings, and the supply for a shift: a battery's
    capacity and peak current, a genset's mean power and the supercapacitor that buffers
    the rest (docs/size.md)."""
    if not isinstance(model, Model):
        model = load(model)
    cat_p, ncat = _catalog(catalog)
    err = ffi.new("ddh_error *")
    s = ffi.new("ddh_size_machine *")
    try:
        o = ffi.new("ddh_size_machine_opts *")
        o.shift = quantity(shift, "s")
        o.soc_window = quantity(battery_window, "1")
        o.v_low = float(supercap_low)
        o.a_lo, o.a_hi = quantity(line_a[0], "Pa"), quantity(line_a[1], "Pa")
        o.b_lo, o.b_hi = quantity(line_b[0], "Pa"), quantity(line_b[1], "Pa")
        o.index = float(index)
        o.eta_hm = float(eta_hm) if eta_hm is not None else math.nan
        o.same_series = 1 if same_series else 0
        _check(lib.ddh_size_machine_run(model._m, cat_p, ncat, o, s, err), err)
        name = lambda i: _str(lib.ddh_model_component_name(model._m, i))
        pumps = [ffi.string(cat_p[i].name).decode() for i in range(ncat)]
        units = []
        for k in range(s.nunits):
            u = s.unit[k]
            d = {"cylinder": name(u.cylinder), "ddh_unit": bool(u.has_unit),
                 "speed_m_s": u.speed, "travel_m": u.travel,
                 "a_band_Pa": (u.a_lo, u.a_hi), "b_band_Pa": (u.b_lo, u.b_hi),
                 "sized": bool(u.sized)}
            if u.sized:
                r = u.size
                p = r.pair[r.best]
                d.update({"R_A": r.ra, "p1": pumps[p.p1], "p2": pumps[p.p2], "R_Q": p.rq,
                          "speed_rad_s": p.speed, "accumulator_a_m3": r.acc_a_volume,
                          "accumulator_b_m3": r.acc_b_volume, "p_cap_Pa": r.p_cap,
                          "torque_Nm": r.torque, "ok": bool(r.ok), "verdict": _str(r.verdict)})
            units.append(d)
        motors = [{"motor": name(mm.run.motor), "peak_torque_Nm": mm.run.peak_torque,
                   "rms_torque_Nm": mm.run.rms_torque, "peak_speed_rad_s": mm.run.peak_speed,
                   "max_torque_Nm": mm.max_torque, "rated_torque_Nm": mm.rated_torque,
                   "max_speed_rad_s": mm.max_speed, "ok": bool(mm.ok)}
                  for mm in (s.motor[k] for k in range(s.nmotors))]
        return {"cycle_s": s.cycle.duration, "cycles": s.cycles, "units": units,
                "motors": motors, "demand_J": s.demand, "demand_mean_W": s.demand_mean,
                "demand_peak_W": s.demand_peak, "buffer_J": s.buffer,
                "shift_energy_J": s.shift_energy, "bus_voltage_V": s.bus_voltage,
                "battery_capacity_Ah": s.battery_capacity / 3600.0,
                "battery_peak_current_A": s.battery_peak_current,
                "supercapacitor_F": s.supercap, "fuel_shift_m3": s.fuel_shift,
                "ok": bool(s.ok)}
    finally:
        lib.ddh_size_machine_free(s)
        lib.ddh_free(cat_p)


def size(model, speed, catalog=None, line_a=("0.18 MPa", "0.38 MPa"),
         line_b=("0.93 MPa", "1.0 MPa"), index=1.4, eta_hm=None, same_series=False,
         cylinder=None, top=5):
    """The DDH design assistant, as `ddh size`: pump pairs from a catalog (default the
    shipped data/pumps.yaml) matched to the cylinder's area ratio and the required lifting
    speed, accumulators for the pressure bands of line A and the rod side, the motor's
    torque and speed against its ratings."""
    if not isinstance(model, Model):
        model = load(model)
    cat_p, ncat = _catalog(catalog)
    err = ffi.new("ddh_error *")
    try:
        o = ffi.new("ddh_size_opts *")
        o.speed = quantity(speed, "m/s")
        o.a_lo, o.a_hi = quantity(line_a[0], "Pa"), quantity(line_a[1], "Pa")
        o.b_lo, o.b_hi = quantity(line_b[0], "Pa"), quantity(line_b[1], "Pa")
        o.index = float(index)
        o.eta_hm = float(eta_hm) if eta_hm is not None else math.nan
        o.same_series = 1 if same_series else 0
        cname = _cylinder_arg(cylinder)
        o.cylinder = cname
        r = ffi.new("ddh_size_result *")
        _check(lib.ddh_size(model._m, cat_p, ncat, o, r, err), err)
        pumps = [ffi.string(cat_p[i].name).decode() for i in range(ncat)]
        pairs = [{"p1": pumps[p.p1], "p2": pumps[p.p2], "R_Q": p.rq, "mismatch": p.mismatch,
                  "speed_rad_s": p.speed, "speed_ok": bool(p.speed_ok)}
                 for p in (r.pair[i] for i in range(min(r.npairs, top)))]
        return {
            "cylinder": _str(lib.ddh_model_component_name(model._m, r.cylinder)),
            "R_A": r.ra, "A1_m2": r.a1, "A3_m2": r.a3, "stroke_m": r.stroke,
            "load_force_N": r.load_force, "pairs": pairs,
            "best": pairs[r.best] if 0 <= r.best < len(pairs) else None,
            "p_cap_Pa": r.p_cap, "torque_Nm": r.torque, "motor_speed_rad_s": r.motor_speed,
            "eta_hm": r.eta_hm,
            "accumulator_b": {"stroke_volume_m3": r.dv_b, "volume_m3": r.acc_b_volume,
                              "standard_m3": lib.ddh_standard_accumulator(r.acc_b_volume),
                              "precharge_Pa": r.acc_b_precharge},
            "accumulator_a": {"stroke_volume_m3": r.dv_a, "volume_m3": r.acc_a_volume,
                              "standard_m3": lib.ddh_standard_accumulator(r.acc_a_volume),
                              "precharge_Pa": r.acc_a_precharge},
            "motor": {"rated_torque_Nm": r.rated_torque, "max_torque_Nm": r.max_torque,
                      "max_speed_rad_s": r.max_speed},
            "ok": bool(r.ok), "verdict": _str(r.verdict)}
    finally:
        lib.ddh_free(cat_p)
