"""The registry of scene kinds: one schema, defaults in one place, settings hashes."""

import copy
from pathlib import Path

import pytest
import yaml

from stickslip.model import io
from stickslip.workflow import pipeline
from stickslip.workflow.registry import (KINDS, ConfigError, StaleDatasetError, config_schema,
                                         resolve_config, settings_hash)

ROOT = Path(__file__).resolve().parents[1]


def test_committed_schema_is_the_generated_one():
    text = (ROOT / "workflow/schemas/config.schema.yaml").read_text()
    assert yaml.safe_load(text) == yaml.safe_load(yaml.safe_dump(config_schema()))


def test_every_kind_declares_defaults_and_a_figure():
    for name, kind in KINDS.items():
        for key, prop in kind.settings.items():
            assert "default" in prop or key in kind.required + kind.optional, (name, key)
        assert kind.figures and kind.caption and kind.required_variables


def test_resolve_fills_every_default_and_names_are_free():
    cfg = {"scenes": {"my_map": {"kind": "stick_map", "n_alpha": 11}}}
    res = resolve_config(cfg)
    s = res["scenes"]["my_map"]
    assert s == {"kind": "stick_map", "alpha": [-3.0, 3.0], "lam": [-1.5, 1.5],
                 "n_alpha": 11, "n_lam": 301}
    assert res["chunk_size"] == 250 and res["dask"] == {"scheduler": "threads", "workers": 2}
    assert cfg == {"scenes": {"my_map": {"kind": "stick_map", "n_alpha": 11}}}  # untouched


def test_hash_ignores_key_order_int_float_and_plot_only_settings():
    a = {"kind": "time_history", "a": 10, "Omega": 0.09, "eta": 0.5, "last": 60.0}
    b = {"last": 30.0, "eta": 0.5, "Omega": 0.09, "a": 10.0, "kind": "phase_portrait"}
    ra = resolve_config({"scenes": {"x": a}})["scenes"]["x"]
    rb = resolve_config({"scenes": {"y": b}})["scenes"]["y"]
    assert settings_hash(ra) == settings_hash(rb)  # same dataset for both figures
    c = dict(a, dt=0.01)
    assert settings_hash(resolve_config({"scenes": {"x": c}})["scenes"]["x"]) != \
        settings_hash(ra)


@pytest.mark.parametrize("scene,key", [
    ({"kind": "nope"}, "scenes.s.kind"),
    ({"kind": "stick_map", "n_alfa": 3}, "scenes.s.n_alfa"),
    ({"kind": "stick_map", "n_alpha": 1}, "scenes.s.n_alpha"),
    ({"kind": "stick_map", "alpha": [3.0, -3.0]}, "scenes.s.alpha"),
    ({"kind": "time_history", "a": 1.0, "Omega": 1.0, "eta": 1.5}, "scenes.s.eta"),
    ({"kind": "time_history", "a": 1.0, "Omega": 1.0}, "scenes.s"),
])
def test_bad_settings_are_refused_naming_the_key(scene, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        resolve_config({"scenes": {"s": scene}})


def test_bad_scene_names_and_globals_are_refused():
    with pytest.raises(ConfigError, match="scene name"):
        resolve_config({"scenes": {"my-map": {"kind": "stick_map"}}})
    with pytest.raises(ConfigError, match="chunk_size"):
        resolve_config({"chunk_size": 0, "scenes": {"m": {"kind": "stick_map"}}})
    with pytest.raises(ConfigError, match="scenes"):
        resolve_config({"scenes": {}})


def test_plan_of_the_paper_config():
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    p = pipeline.plan(cfg)
    # fig11 and fig12 share one dataset; every scene has its figure
    assert p.scene_datasets("fig11") == p.scene_datasets("fig12")
    assert set(cfg["scenes"]) <= set(p.figures)
    assert "map_comparison_locus_fit" in p.figures
    assert p.datasets["map_comparison_locus"].n_points == 8 * 120 * 60
    assert set(p.tables) == {"map_comparison", "claims"}


def test_stale_dataset_is_refused_naming_the_scene(tmp_path):
    cfg = {"scenes": {"tiny": {"kind": "stick_map", "n_alpha": 5, "n_lam": 4}}}
    ds = pipeline.compute_dataset(cfg, "tiny")
    path = tmp_path / "tiny.nc"
    io.write_netcdf(ds, path)
    s = resolve_config(cfg)["scenes"]["tiny"]
    assert pipeline.open_scene_dataset(path, "tiny", s)["region"].shape == (4, 5)
    changed = copy.deepcopy(cfg)
    changed["scenes"]["tiny"]["n_lam"] = 6
    with pytest.raises(StaleDatasetError, match="scene tiny"):
        pipeline.plot_figure(changed, "tiny", [str(path)], tmp_path / "fig")
    assert not (tmp_path / "fig.png").exists()


def test_figure_formats_default_to_both_in_drawing_order_and_are_validated():
    cfg = {"scenes": {"m": {"kind": "stick_map"}}}
    assert resolve_config(cfg)["figure_formats"] == ["png", "pdf"]
    assert resolve_config({**cfg, "figure_formats": ["pdf", "png"]})["figure_formats"] == \
        ["png", "pdf"]
    assert resolve_config({**cfg, "figure_formats": ["pdf"]})["figure_formats"] == ["pdf"]
    for bad, what in (([], "should be non-empty"), (["svg"], "'svg' is not one of"),
                      (["png", "png"], "non-unique"), ("png", "is not of type 'array'")):
        with pytest.raises(ConfigError, match=f"config key figure_formats.*{what}"):
            resolve_config({**cfg, "figure_formats": bad})
    # the plan draws, lists and archives only those formats
    p = pipeline.plan({**cfg, "figure_formats": ["pdf"]})
    assert p.targets() == ["figures/m.pdf"]
    assert p.manifest()["m"]["figures"] == ["figures/m.pdf"]
    assert pipeline.plan(cfg).targets() == ["figures/m.png", "figures/m.pdf"]


def test_save_writes_only_the_formats_asked_for(tmp_path):
    import matplotlib.pyplot as plt

    from stickslip.paper import plotting

    for formats in (["png"], ["pdf"], ["png", "pdf"]):
        fig, ax = plt.subplots()
        ax.plot([0, 1], [0, 1])
        stem = tmp_path / "-".join(formats) / "f"
        plotting.save(fig, stem, formats)
        assert sorted(q.suffix for q in stem.parent.iterdir()) == sorted(f".{x}" for x in formats)
        assert not plt.fignum_exists(fig.number)
    fig = plt.figure()
    with pytest.raises(ValueError, match="non-empty subset of png, pdf"):
        plotting.save(fig, tmp_path / "g", ["svg"])
    with pytest.raises(ValueError, match="non-empty subset of png, pdf"):
        plotting.save(fig, tmp_path / "g", [])
    plt.close(fig)
    assert not (tmp_path / "g.png").exists()


def test_a_scene_writes_its_main_dataset_under_its_own_name_and_parts_beside_it():
    cfg = resolve_config({"scenes": {"m": {"kind": "stick_map"},
                                     "mc": {"kind": "map_comparison", "a": [1.0, 10.0],
                                            "Omega": [0.1, 1.0], "eta": [0.5],
                                            "locus_eta": [0.5]}}})
    p = pipeline.plan(cfg)
    assert p.scene_datasets("m") == {"main": "m"}
    assert p.scene_datasets("mc") == {"main": "mc", "locus": "mc_locus"}
    manifest = p.manifest()
    assert [Path(f).stem for f in manifest["m"]["data"]] == ["m"]
    assert sorted(Path(f).stem for f in manifest["mc"]["data"]) == ["mc", "mc_locus"]
