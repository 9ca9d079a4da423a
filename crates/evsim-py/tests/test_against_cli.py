"""The binding gives what the command line gives: the same summary.json, to the last digit
printed, the same timeseries.csv columns, the same label and performance figures."""

import csv
import json

import numpy as np
import pytest

import evsim
from conftest import BOLT, CAMRY, DC, ROOT, TESLA, run_cli


def without_command(summary):
    """A summary as JSON holds it (floats printed and read back exactly), without the command line that made it (the
    binding's runs have none)."""
    s = json.loads(json.dumps(summary))
    s["inputs"] = {k: v for k, v in s["inputs"].items() if k != "command"}
    return s


def read_csv_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: np.array([float(r[i]) for r in body]) for i, name in enumerate(header)}


@pytest.mark.parametrize(
    "vehicle, cycle, mode",
    [
        (BOLT, "udds", "backward"),
        (TESLA, "us06", "backward"),
        (TESLA, "hwfet", "forward"),
        (DC, "hwfet", "forward"),
        (CAMRY, "ftp75", "backward"),
    ],
)
def test_vehicle_run_matches_the_cli(cli, tmp_path, vehicle, cycle, mode):
    out = tmp_path / "out"
    run_cli(cli, "run", "--vehicle", vehicle, "--cycle", cycle, "--mode", mode, "--no-plots", "-q", "--out", out)
    run = evsim.run(evsim.Vehicle.from_file(vehicle), cycle, mode=mode)
    expected = json.loads((out / "summary.json").read_text())
    # Equal as parsed: every figure to the last digit summary.json prints (shortest round trip),
    # and what made the run (the resolved vehicle, the cycle's hash), but the command line.
    assert run.summary["inputs"]["command"] == []
    assert without_command(run.summary) == without_command(expected)
    assert run.ledger == expected["ledger"]
    columns = read_csv_columns(out / "timeseries.csv")
    assert list(run.history) == list(columns)
    for name, values in columns.items():
        assert run.history[name].dtype == np.float64
        np.testing.assert_array_equal(run.history[name], values, err_msg=name)
    if vehicle == DC:
        dc = read_csv_columns(out / "dc_drive.csv")
        assert list(run.dc_drive_history) == list(dc)
        for name, values in dc.items():
            np.testing.assert_array_equal(run.dc_drive_history[name], values, err_msg=name)
    else:
        assert run.dc_drive_history == {}


def test_paper_run_matches_the_cli(cli, tmp_path):
    out = tmp_path / "paper"
    run_cli(cli, "run", "--set", "controller.ki_per_v_s=0.1", "--no-plots", "-q", "--out", out)
    run = evsim.run_paper(overrides={"controller.ki_per_v_s": 0.1})
    expected = json.loads((out / "summary.json").read_text())
    assert without_command(run.summary) == without_command(expected)
    assert run.summary["inputs"]["resolved"]["controller"]["ki_per_v_s"] == 0.1
    columns = read_csv_columns(out / "timeseries.csv")
    assert list(run.history) == list(columns)
    for name, values in columns.items():
        np.testing.assert_array_equal(run.history[name], values, err_msg=name)
    assert run.history["quadrant"].dtype == np.uint8


def test_label_and_perf_match_the_cli(cli, tmp_path):
    run_cli(cli, "label", "--vehicle", BOLT, "-q", "--out", tmp_path / "label")
    run_cli(cli, "perf", "--vehicle", BOLT, "-q", "--out", tmp_path / "perf")
    bolt = evsim.Vehicle.from_file(BOLT)
    assert evsim.label(bolt) == json.loads((tmp_path / "label" / "label.json").read_text())
    assert evsim.perf(bolt) == json.loads((tmp_path / "perf" / "perf.json").read_text())


def test_a_conventional_cars_label_and_fuel_match_the_cli(cli, tmp_path):
    run_cli(cli, "label", "--vehicle", CAMRY, "-q", "--out", tmp_path / "label")
    camry = evsim.Vehicle.from_file(CAMRY)
    label = evsim.label(camry)
    assert label == json.loads((tmp_path / "label" / "label.json").read_text())
    assert label["fuel"]["method"] == "derived 5-cycle"
    fuel = evsim.run(camry, "hwfet").summary["fuel"]
    assert fuel["fuel"] == "gasoline" and fuel["fuel_economy_basis"] == "cycle"
    assert 10.0 < fuel["fuel_economy_mpg"] < 80.0


def test_sweep_matches_the_cli(cli, tmp_path):
    spec = tmp_path / "sweep.toml"
    spec.write_text(
        f'vehicle = "{ROOT / BOLT}"\n'
        'cycles = ["udds", "hwfet"]\n'
        '[[parameter]]\nkey = "body.mass_kg"\nvalues = [1400.0, 1700.0, 2000.0]\n'
        '[[parameter]]\nkey = "battery.soc_initial"\nuniform = [0.5, 0.95]\n'
        "[design]\nsamples = 4\nseed = 7\n"
    )
    run_cli(cli, "sweep", spec, "-q", "--out", tmp_path / "out")
    table = evsim.sweep(spec)
    with open(tmp_path / "out" / "results.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(table) == len(rows) == 2 * 3 * 4
    assert list(table.keys()) == list(rows[0].keys())
    for name in table.keys():
        got = table[name]
        if name in ("cycle", "error"):
            assert [x or "" for x in got] == [r[name] for r in rows]
        else:
            np.testing.assert_array_equal(got, np.array([float(r[name]) for r in rows]), err_msg=name)


def test_shards_written_by_the_binding_merge_into_the_clis_whole_sweep(cli, tmp_path):
    """Three shards run through the binding, each into its results file, join (by the binding's
    merge and by the command line's) into the file `evsim sweep` writes whole, to the byte; a
    shard left out, or one of another design, is refused and nothing is written."""
    spec = tmp_path / "sweep.toml"
    spec.write_text(
        f'vehicle = "{ROOT / BOLT}"\n'
        'cycles = ["udds"]\n'
        '[[parameter]]\nkey = "body.mass_kg"\nvalues = [1400.0, 1500.0, 1600.0, 1700.0, 1800.0]\n'
    )
    run_cli(cli, "sweep", spec, "-q", "--no-plots", "--out", tmp_path / "whole")
    parts = [tmp_path / f"part-{i}.csv" for i in (1, 2, 3)]
    for i, p in enumerate(parts, 1):
        evsim.sweep(spec, shard=f"{i}/3", out=p)
    merged = evsim.merge(parts, tmp_path / "merged.csv")
    assert merged["cases"] == 5 and merged["format"] == "csv"
    whole = (tmp_path / "whole" / "results.csv").read_bytes()
    assert (tmp_path / "merged.csv").read_bytes() == whole
    run_cli(cli, "sweep", "merge", *parts, "--out", tmp_path / "by-cli.csv")
    assert (tmp_path / "by-cli.csv").read_bytes() == whole
    with pytest.raises(evsim.EvsimError, match="cases are missing"):
        evsim.merge(parts[:2], tmp_path / "two.csv")
    assert not (tmp_path / "two.csv").exists()
    other = tmp_path / "other.toml"
    other.write_text(spec.read_text().replace("1800.0", "1900.0"))
    evsim.sweep(other, shard="3/3", out=tmp_path / "other-3.csv")
    with pytest.raises(evsim.EvsimError, match="another sweep design"):
        evsim.merge(parts[:2] + [tmp_path / "other-3.csv"], tmp_path / "mixed.csv")
    # A resumed shard that is already whole runs nothing again and stays the same.
    before = parts[0].read_bytes()
    evsim.sweep(spec, shard="1/3", out=parts[0], resume=True)
    assert parts[0].read_bytes() == before


@pytest.mark.parametrize("mode", ["backward", "forward"])
def test_a_run_at_an_ambient_temperature_matches_the_cli(cli, tmp_path, mode):
    bolt = str(ROOT / "vehicles/chevrolet-bolt-ev-2020.toml")
    out = tmp_path / "out"
    run_cli(cli, "run", "--vehicle", bolt, "--cycle", "udds", "--mode", mode, "--ambient-c", "-6.7", "--soak-c", "0",
            "--no-plots", "-q", "--out", out)
    run = evsim.run(evsim.Vehicle.from_file(bolt), "udds", mode=mode, ambient_c=-6.7, soak_c=0.0)
    expected = json.loads((out / "summary.json").read_text())
    assert without_command(run.summary) == without_command(expected)
    assert run.summary["thermal"]["ambient_c"] == -6.7 and run.summary["thermal"]["pack_start_c"] == 0.0
    assert run.ledger["cabin_heating_wh"] > 0
    columns = read_csv_columns(out / "timeseries.csv")
    assert list(run.history) == list(columns) and "cabin_c" in columns
    for name, values in columns.items():
        np.testing.assert_array_equal(run.history[name], values, err_msg=name)
    with pytest.raises(ValueError, match="soak_c"):
        evsim.run(evsim.Vehicle.from_file(bolt), "udds", soak_c=0.0)


def test_the_label_and_perf_at_an_ambient_temperature_match_the_cli(cli, tmp_path):
    bolt = str(ROOT / "vehicles/chevrolet-bolt-ev-2020.toml")
    run_cli(cli, "label", "--vehicle", bolt, "--ambient-c", "-10", "-q", "--out", tmp_path / "l")
    run_cli(cli, "perf", "--vehicle", bolt, "--ambient-c", "-10", "-q", "--out", tmp_path / "p")
    v = evsim.Vehicle.from_file(bolt)
    assert evsim.label(v, ambient_c=-10.0) == json.loads((tmp_path / "l/label.json").read_text())
    p = json.loads((tmp_path / "p/perf.json").read_text())
    assert evsim.perf(v, ambient_c=-10.0)["ambient_c"] == p["ambient_c"] == -10.0


def test_size_matches_the_cli(cli, tmp_path):
    spec = ROOT / "examples" / "size-wltc-400km.toml"
    run_cli(cli, "size", spec, "-q", "--no-plots", "--out", tmp_path / "s")
    cli_report = json.loads((tmp_path / "s" / "sizing.json").read_text())
    report = evsim.size(spec)
    design = report.pop("design_toml")
    for r in (report, cli_report):
        r.pop("seconds")
        r.pop("spec")
    assert report == cli_report
    assert design == (tmp_path / "s" / "design.toml").read_text()
    # A specification no design meets: no design, and the requirement it misses.
    bad = tmp_path / "bad.toml"
    bad.write_text(spec.read_text().replace("range_km = 400.0", "range_km = 4000.0").replace(
        '"../vehicles/', f'"{ROOT}/vehicles/'))
    report = evsim.size(bad)
    assert report["feasible"] is False and report["design_toml"] is None
    assert [u["name"] for u in report["unmet"]] == ["range_km"]
