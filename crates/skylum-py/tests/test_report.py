"""`skylum.report` writes what `skylum report` writes, byte for byte, and refuses bad input."""

import pathlib

import pytest

import skylum

from conftest import run_cli


def files(d: pathlib.Path):
    return {p.name: p.read_bytes() for p in sorted(d.iterdir()) if p.is_file()}


def test_report_is_the_command_line_s_byte_for_byte(kider_root, cli, tmp_path):
    capture = kider_root / "2013-05-27___12.00.00"
    models = ["cie", "perez", "physical-fast"]
    r = skylum.report(tmp_path / "py", capture, models)
    assert pathlib.Path(r.files[-1]).name == "index.html"
    assert r.medians.startswith("| model |") and "physical-fast" in r.medians
    out = run_cli(cli, ["report", "--measured", str(capture), "--out", str(tmp_path / "cli"), "--models", ",".join(models)])
    assert out.returncode == 0, out.stderr
    a, b = files(tmp_path / "py"), files(tmp_path / "cli")
    assert a.keys() == b.keys()
    assert [k for k in a if a[k] != b[k]] == []
    assert (tmp_path / "py" / "medians.md").read_text() == r.medians


def test_report_refusals(tmp_path):
    with pytest.raises(ValueError, match="nope"):
        skylum.report(tmp_path / "o", tmp_path, ["cie", "nope"])
    with pytest.raises(ValueError, match="error sideways"):
        skylum.report(tmp_path / "o", tmp_path, error="sideways")
    with pytest.raises(ValueError, match="hosek"):
        skylum.report(tmp_path / "o", tmp_path, ["hosek"], spectral=[300.0, 400.0])
    with pytest.raises(OSError, match="no such file"):
        skylum.report(tmp_path / "o", tmp_path / "missing", ["cie"])
    assert not (tmp_path / "o").exists()
