"""What the scene-kind tests check alike: a scene's bad settings refused as one-line
config errors naming the key, and an archive made of a config's results written as the
workflow writes them."""

import pytest

from stickslip.model import io
from stickslip.workflow import pipeline
from stickslip.workflow.registry import ConfigError, resolve_config


def assert_one_line_config_errors(cases):
    """Each ``(scene, key, text)`` of ``cases``, as the scene ``s`` of a config, is refused
    by ``resolve_config`` with a ``ConfigError`` of one line that starts ``config key
    <key>`` and holds ``text``.

    Raises
    ------
    AssertionError
        A case is accepted, or its message is not so.
    """
    for scene, key, text in cases:
        with pytest.raises(ConfigError) as exc:
            resolve_config({"scenes": {"s": scene}})
        msg = str(exc.value)
        assert msg.startswith(f"config key {key}"), (scene, msg)
        assert text in msg and "\n" not in msg, msg


def archive_of_results(cfg, results, out):
    """Every dataset and figure of ``cfg``'s plan written under ``results`` (as the
    workflow writes them), then the archive ``out`` made of them; its path.

    Raises
    ------
    stickslip.workflow.registry.ConfigError
        ``cfg`` is not a valid config.
    """
    from stickslip.workflow import archive

    p = pipeline.plan(cfg)
    for d in p.datasets.values():
        (results / d.path).parent.mkdir(parents=True, exist_ok=True)
        io.write_netcdf(pipeline.compute_dataset(cfg, d.scene), results / d.path)
    for fid, f in p.figures.items():
        pipeline.plot_figure(cfg, fid, [str(results / p.datasets[x].path) for x in f.datasets],
                             results / "figures" / fid)
    return archive.make_archive(cfg, results, out)
