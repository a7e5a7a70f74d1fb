"""compare.py's run-by-run check: quick runs matched to the full run's by their scene."""
import importlib.util

from conftest import STUDY, FixtureDatabase, drag_record

spec = importlib.util.spec_from_file_location("compare", STUDY / "compare.py")
compare = importlib.util.module_from_spec(spec)
spec.loader.exec_module(compare)

SCENE = {"name": "drag_mach1", "sph": {"neighbours": 58}}


def test_runs_of_one_scene_match_across_a_switch_added_since(tmp_path):
    (tmp_path / "full").mkdir()
    (tmp_path / "quick").mkdir()
    full, quick = FixtureDatabase(tmp_path / "full"), FixtureDatabase(tmp_path / "quick")
    full.add_run("table2", {"seed": 1}, scene=SCENE, wall_time_s=10.0)
    full.add_run("table2", {"seed": 2}, scene={**SCENE, "seed": 2}, drag=drag_record(r_eff=0.2))
    # The quick solver writes a switch the full one did not have, with its default.
    newer = {"name": "drag_mach1", "sph": {"neighbours": 58, "cell_size": 1.5}}
    quick.add_run("table2", {"seed": 1}, scene=newer, wall_time_s=12.0)
    quick.add_run("table2", {"seed": 2}, scene={**newer, "seed": 2}, drag=drag_record(r_eff=0.21))
    quick.add_run("table2", {"seed": 3}, scene={**newer, "seed": 3})
    same = compare.same_scene_runs(full.open(), quick.open())
    # Seed 1 matches with the same record (its wall time aside), seed 2 matches with another
    # r_eff, and seed 3 has no run in the full database.
    assert same == {"quick_runs": 3, "matched": 2, "identical": 1}
