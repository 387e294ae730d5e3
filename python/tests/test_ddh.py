"""The Python package against the ddh command: the same model gives the same numbers, bit
for bit, whichever way it is run. DDH_EXE names the ddh binary (CTest sets it and
DDH_LIBRARY); without it the tests take build/ddh."""

import csv
import json
import math
import os
import re
import subprocess
import sys

import numpy as np
import pytest

import ddh

TOP = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
MODELS = os.path.join(TOP, "models")
EXE = os.environ.get("DDH_EXE", os.path.join(TOP, "build", "ddh"))
P2 = os.path.join(MODELS, "prototype2.yaml")


def cli(*args):
    p = subprocess.run([EXE, *args], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p.stdout


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    data = np.array([[float(x) if x != "" else math.nan for x in r] for r in rows[1:]])
    return rows[0], data


def same_bits(a, b):
    """Equal as IEEE doubles, NaN where both are NaN."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if a.shape != b.shape:
        return False
    nan = np.isnan(a)
    return bool(np.array_equal(nan, np.isnan(b)) and
                np.array_equal(a[~nan].view(np.int64), b[~nan].view(np.int64)))


def test_load_check_params():
    m = ddh.load(P2, set={"payload.mass": "200 kg"})
    assert m.param("payload.mass") == 200.0
    assert m.param_unit("acc_b.precharge") == "Pa"
    c = m.check()
    assert c["nodes"]["line_b"] == "hydraulic"
    assert c["components"]["p1"]["type"] == "pump"
    assert c["states"] == c["structure"]["states"] > 0
    assert c["outputs"] == len(m.channels) and "cylinder.position_m" in m.channels
    pump = {p["name"]: p for p in ddh.params("pump")}
    assert pump["displacement"]["unit"] == "cm3/rev" and pump["displacement"]["required"]
    assert pump["drain_limit"]["unit"] == "MPa" and pump["drain_limit"]["default"] == 0.3
    assert pump["volumetric_efficiency"]["max"] == 1 and not pump["volumetric_efficiency"]["required"]
    assert "pump" in ddh.types() and "battery" in ddh.types()
    assert any(i["key"] == "speed_ref" for i in ddh.inputs("pmsm"))


def test_errors_carry_ddh_messages(tmp_path):
    with pytest.raises(ddh.Error) as e:
        ddh.load(P2, set={"payload.mass": "-5 kg"})
    assert e.value.status == "DDH_ERR_RANGE"
    assert "payload.mass" in str(e.value) and "-5 kg" in str(e.value) and "(0 kg" in str(e.value)
    with pytest.raises(ddh.Error) as e:
        ddh.load(tmp_path / "none.yaml")
    assert e.value.status == "DDH_ERR_IO"
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nnodes:\n  a: {volume: 1 L, initial_pressure: 1 MPa}\n"
                   "components:\n  t: {type: tank, port: b}\nscenario: {duration: 1 s}\n")
    with pytest.raises(ddh.Error) as e:
        ddh.load(bad)
    assert "bad.yaml:5" in str(e.value) and '"b"' in str(e.value)
    with pytest.raises(ddh.Error):
        ddh.params("no_such_type")
    with pytest.raises(ddh.Error) as e:
        ddh.load(P2).simulate(every="1 parsec")
    assert "parsec" in str(e.value)
    with pytest.raises(KeyError):
        ddh.load(P2).simulate()["no.such_channel"]


def test_simulate_equals_cli_csv_bit_for_bit(tmp_path):
    out = tmp_path / "run.csv"
    cli("simulate", P2, "--set", "payload.mass=200kg", "--every", "1ms", "--out", str(out),
        "--quiet")
    header, data = read_csv(out)
    r = ddh.load(P2, set={"payload.mass": "200 kg"}).simulate(every="1 ms")
    assert header == r.keys()
    assert len(r) == 14001
    assert same_bits(r.table, data)
    assert same_bits(r["line_b.p_Pa"], data[:, header.index("line_b.p_Pa")])
    assert same_bits(r.time, data[:, 0])


def test_summary_and_energy_as_the_cli_gives_them():
    cli_summary = json.loads(cli("simulate", P2, "--json"))
    r = ddh.load(P2).simulate()
    s = r.summary
    for k in ("nodes", "ratings", "energy_J", "oil_mass_kg", "final"):
        assert s[k] == cli_summary[k]
    e = r.energy
    assert abs(e["residual"]) < 1e-4 * e["electrical_in"]
    losses = sum(i["value"] for i in e["items"].values() if i["kind"] == "loss")
    assert math.isclose(losses, e["losses"], rel_tol=1e-12)
    assert e["items"]["p1.leakage"]["kind"] == "loss"
    assert r.solver["steps"] > 0 and r.solver["method"] in ("bdf", "sdirk", "esdirk")
    assert math.isnan(r.solver["fixed_step"])  # prototype2 runs the variable-step esdirk


def test_session_inputs_and_snapshots():
    m = ddh.load(P2)
    s = m.start()
    s.set_input("motor.speed_ref", "500 rpm")
    s.advance(1.0)
    assert s.time == 1.0
    w = s.get("motor.speed_rad_s")
    assert abs(w - 500 * 2 * math.pi / 60) < 0.01 * 52.36
    assert s.outputs()["motor.speed_rad_s"] == w
    state = s.snapshot()
    s.advance("1.5 s")
    x = s.get("cylinder.position_m")
    other = m.start().restore(state)  # another session of the same model
    assert other.time == 1.0
    other.set_input("motor.speed_ref", "500 rpm")  # inputs are the caller's, not the state's
    other.advance(1.5)
    assert abs(other.get("cylinder.position_m") - x) < 1e-6 * 0.3  # restarted: rtol
    s.set_input("motor.speed_ref", None)  # back to the scenario's table
    s.advance(2.0)
    with pytest.raises(ddh.Error):
        s.set_input("motor.no_such_input", 1.0)
    with pytest.raises(ddh.Error):
        s.advance(1.0)  # the past
    with pytest.raises(ddh.Error):
        s.restore(b"not a state")


def test_sweep_as_the_cli_sweeps(tmp_path):
    out = tmp_path / "sweep.csv"
    cli("sweep", P2, "--vary", "payload.mass=100kg:200kg:3", "--jobs", "2", "--out", str(out),
        "--quiet")
    with open(out, newline="") as f:
        rows = sorted(csv.DictReader(f), key=lambda r: int(r["run"]))
    res = ddh.sweep(ddh.load(P2), vary={"payload.mass": "100kg:200kg:3"}, jobs=2)
    assert len(res) == 3 and list(res["payload.mass"]) == [100.0, 150.0, 200.0]
    for rec, row in zip(res, rows):
        assert rec["status"] == row["status"] == "ok"
        for k in ("final_position_m", "max_position_m", "line_b.p_max_Pa", "electrical_in_J",
                  "losses_J", "residual_J"):
            assert math.isclose(rec[k], float(row[k]), rel_tol=1e-9, abs_tol=1e-12), k
        assert int(rec["steps"]) == int(row["steps"])
    res = ddh.sweep(P2, vary={"payload.mass": ["100 kg", 1e9]}, jobs=1)
    assert res["status"][0] == "ok" and res["status"][1] == "failed"
    assert "payload.mass" in res["error"][1]


def test_analyses_as_dicts():
    m = ddh.load(P2)
    lk = m.leakage()
    cli_lk = json.loads(cli("leakage", P2, "--json"))
    assert lk["geometry"]["R_A"] == pytest.approx(cli_lk["geometry"]["R_A"], rel=1e-9)
    for case in cli_lk["cases"]:
        got = lk["cases"][case["case"]]
        assert got["drains"] == case["drains"]
        assert got["dV_total_m3"] == pytest.approx(case["dV_total_m3"], rel=1e-9, abs=1e-15)
    en = ddh.energy(m)
    lift = en["phases"]["lift"]
    assert lift["duration_s"] > 1 and lift["E_pot_J"] > 0
    assert 0 < lift["efficiency_total"] < 1
    sz = ddh.size(m, speed="0.05 m/s")
    assert sz["best"] is not None and sz["R_A"] == pytest.approx(lk["geometry"]["R_A"])
    mach = ddh.energy(os.path.join(MODELS, "zonal-two-axes.yaml"), machine=True)
    assert len(mach["zones"]) == 2 and mach["reused_J"] > 0
    assert abs(mach["residual_J"]) < 0.01 * mach["supplied_J"]


def test_compare_and_size_machine_as_the_cli_gives_them():
    """ddh.compare and ddh.size_machine are `ddh compare --json` and `ddh size --machine
    --json` (the CLI prints ten digits)"""
    a, b = os.path.join(MODELS, "two-zones-bus.yaml"), os.path.join(MODELS, "zonal-two-axes.yaml")
    c = ddh.compare(a, b)
    j = json.loads(cli("compare", a, b, "--json"))
    assert c["saving_percent"] == pytest.approx(j["saving_percent"], rel=1e-9)
    for side in ("a", "b"):
        assert c[side]["source_J"] == pytest.approx(j[side]["source_J"], rel=1e-9)
        for g, v in j[side]["losses_J"].items():
            assert c[side]["losses_J"][g] == pytest.approx(v, rel=1e-9, abs=1e-12)
        for n, act in j[side]["actuators"].items():
            assert c[side]["actuators"][n]["took_J"] == pytest.approx(act["took_J"], rel=1e-9)
    t, s = c["a"]["time_s"], c["a"]["source_J_t"]
    assert len(t) == len(s) and s[-1] == pytest.approx(c["a"]["source_J"], rel=1e-9)
    p = subprocess.run([EXE, "size", a, "--machine", "--json"], capture_output=True, text=True)
    assert p.returncode == 3, p.stderr  # its verdict fails: line A above the drain limit
    jm = json.loads(p.stdout)
    sm = ddh.size_machine(a)
    assert not sm["ok"] and not jm["ok"]
    assert sm["cycles"] == pytest.approx(jm["cycles"], rel=1e-9)
    assert sm["battery_capacity_Ah"] == pytest.approx(jm["battery_capacity_Ah"], rel=1e-9)
    for u, ju in zip(sm["units"], jm["units"]):
        assert u["cylinder"] == ju["cylinder"] and u["p1"] == ju["p1"]
        assert u["speed_m_s"] == pytest.approx(ju["speed_m_s"], rel=1e-9)
        assert u["verdict"] == ju["verdict"]
    assert [m["motor"] for m in sm["motors"]] == [m["motor"] for m in jm["motors"]]


def test_thermal_as_the_cli_gives_it():
    model = os.path.join(MODELS, "prototype2-thermal.yaml")
    cli_th = json.loads(cli("thermal", model, "--cycles", "20", "--json"))
    th = ddh.thermal(model, cycles=20)
    assert th["cycles"] == cli_th["cycles"] == 20 and th["oil"] == "oil"
    for name, node in cli_th["nodes"].items():
        assert th["nodes"][name]["equilibrium_K"] == pytest.approx(node["equilibrium_K"], rel=1e-9)
    assert th["trace"].shape == (21, 2) and th["trace"][0, 0] == pytest.approx(293.15)
    assert th["trace"][-1, 0] == pytest.approx(th["nodes"]["oil"]["end_K"])


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    r = ddh.load(P2).simulate()
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == r.keys() and len(df) == len(r)
    assert same_bits(df["line_a.p_Pa"].to_numpy(), r["line_a.p_Pa"])


def test_mat_file_loads_in_scipy(tmp_path):
    sio = pytest.importorskip("scipy.io")
    out = tmp_path / "run.mat"
    cli("simulate", P2, "--every", "1ms", "--out", str(out), "--quiet")
    mat = sio.loadmat(out)
    r = ddh.load(P2).simulate(every="1 ms")
    ch = mat["channels"][0, 0]
    names = [str(x[0][0]) for x in ch["name"]]
    variables = [str(x[0][0]) for x in ch["variable"]]
    units = [str(x[0][0]) if x[0].size else "" for x in ch["unit"]]
    assert names == r.channels
    assert units == [r.units[c] for c in r.channels]
    assert same_bits(mat["time_s"].ravel(), r.time)
    for name, var in zip(names, variables):
        assert re.fullmatch(r"[A-Za-z][A-Za-z0-9_]{0,62}", var)
        assert mat[var].shape == (len(r), 1)
        assert same_bits(mat[var].ravel(), r[name]), name
    s = mat["summary"][0, 0]
    summary = r.summary
    assert s["name"][0] == summary["name"]
    line_b = s["nodes"][0, 0]["line_b"][0, 0]
    assert line_b["p_max_Pa"][0, 0] == summary["nodes"]["line_b"]["p_max_Pa"]
    losses = s["energy_J"][0, 0]["losses"][0, 0]
    assert losses["p1_leakage"][0, 0] == summary["energy_J"]["losses"]["p1.leakage"]
    rating = s["ratings"][0, 0]["p1_max_pressure"][0, 0]
    assert rating["exceeded"][0, 0] == 0 and rating["first_beyond_s"].size == 0


def test_fig13_example_and_readme():
    p = subprocess.run([sys.executable, os.path.join(TOP, "python", "examples", "fig13.py")],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    band = {}
    for line in p.stdout.splitlines():
        f = line.split()
        if len(f) >= 4 and f[2] == "..":
            band[f[0]] = (float(f[1]), float(f[3]))
    assert 0.90 <= band["line_b"][0] and band["line_b"][1] <= 1.02
    assert 0.17 <= band["line_a"][0] and band["line_a"][1] <= 0.40
    # the README's example, run as a newcomer would, from the top of the tree
    with open(os.path.join(TOP, "README.md"), encoding="utf-8") as f:
        readme = f.read()
    code = re.search(r"```python\n(.*?)```", readme, re.S).group(1)
    assert len(code.strip().splitlines()) == 3
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=TOP)
    assert p.returncode == 0, p.stderr
    assert re.search(r"line B 0\.9\d\d \.\. (0\.9\d\d|1\.0\d\d) MPa", p.stdout), p.stdout
