"""`conform --shard I/N` (issue 26): disjoint parts that cover the suite, the same
everywhere, balanced within one scene."""

from __future__ import annotations

from pathlib import Path

import pytest

from harness.cli import main
from harness.conform import select_scenes
from harness.errors import UsageError
from harness.shards import parse_shard, select_shard

SCENES = Path(__file__).parents[2] / "scenes"


@pytest.mark.parametrize("count", [1, 2, 3, 4, 7, 40])
def test_shards_are_disjoint_cover_the_suite_and_are_balanced(count):
    scenes = select_scenes([SCENES])
    parts = [select_shard(scenes, i, count) for i in range(1, count + 1)]
    names = [s.path.name for part in parts for s in part]
    assert sorted(names) == sorted(s.path.name for s in scenes)
    sizes = [len(p) for p in parts]
    assert max(sizes) - min(sizes) <= 1


def test_a_shard_does_not_depend_on_the_order_scenes_are_named():
    scenes = select_scenes([SCENES])
    forward = {s.path.name for s in select_shard(scenes, 2, 3)}
    backward = {s.path.name for s in select_shard(scenes[::-1], 2, 3)}
    assert forward == backward


@pytest.mark.parametrize("text", ["0/3", "4/3", "1/0", "a/b", "1-3", "", "1/3/4"])
def test_a_bad_shard_is_refused(text):
    with pytest.raises(UsageError, match="--shard"):
        parse_shard(text)


def test_conform_names_its_shard_and_refuses_an_empty_one(tmp_path, capsys):
    scene = SCENES / "sphere-one-light.toml"
    assert main(["conform", str(scene), "--shard", "2/2"]) == 2
    assert "--shard 2/2: no scene of 1 falls in it" in capsys.readouterr().err
    assert main(["conform", str(scene), "--shard", "3/2"]) == 2
