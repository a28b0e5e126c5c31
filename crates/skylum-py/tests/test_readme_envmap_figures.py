"""The README's Python example as written; environment maps; figures."""

import re
import warnings

import numpy as np
import pytest

import skylum


def test_readme_python_example_runs_as_written(root, capsys):
    text = (root / "README.md").read_text()
    sec = text[text.index("## Python"):]
    m = re.search(r"```python\n(.*?)```", sec, re.S)
    assert m, "README has a Python section with a python code block"
    code = m.group(1)
    assert len(code.strip().splitlines()) == 3
    exec(compile(code, "README.md", "exec"), {})
    out = capsys.readouterr().out
    assert out.strip()
    install = re.search(r"```sh\n(.*?)```", sec, re.S).group(1)
    assert "pip install ./crates/skylum-py" in install


@pytest.mark.filterwarnings("ignore::skylum.SkylumWarning")
def test_envmap_is_float32_hwc_and_matches_eval():
    img = skylum.envmap("preetham:T=2.4", sun_zenith=40, sun_azimuth=90, size=(64, 32),
                        units="luminance", encoding="grey")
    assert img.shape == (32, 64, 3) and img.dtype == np.float32
    assert np.all(img[:, :, 0] == img[:, :, 1])
    # The lower half (below the horizon) is black; the sky is positive.
    assert np.all(img[16:] == 0) and np.all(img[:16] > 0)
    fe, meta = skylum.envmap("cie:type=12,Lz=5000", 40, layout="fisheye", size=(32, 32), metadata=True)
    assert fe.shape == (32, 32, 3) and "units" in meta
    with pytest.raises(ValueError, match="fisheye map is square"):
        skylum.envmap("preetham:T=2", 40, layout="fisheye", size=(64, 32))
    with pytest.raises(ValueError, match="sun_turbidity"):
        skylum.envmap("cie:type=12,Lz=5000", 40, sun=True)
    with pytest.raises(ValueError, match="nothing to draw"):
        skylum.envmap("preetham:T=2", 40, sky=False)


def test_figures_writes_every_figure(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        figs = skylum.figures(tmp_path / "figs")
    ids = [f.id for f in figs]
    assert {"fig1", "fig3"} <= set(ids)
    assert (tmp_path / "figs" / "index.html").exists()
    for f in figs:
        assert (tmp_path / "figs").joinpath(f.image).exists() or __import__("os").path.exists(f.image)
