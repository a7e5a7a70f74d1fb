"""The loaders: what they read from the campaign database and in which order."""
import math


def test_runs_are_the_finished_ones_in_job_id_order(fixture_database):
    fixture_database.add_run("table2", {"mach": "mach_1", "n_hot_factor": 1, "seed": 2}, job_id="b")
    fixture_database.add_run("table2", {"mach": "mach_1", "n_hot_factor": 1, "seed": 1}, job_id="a")
    fixture_database.add_run("table2", {"mach": "mach_1", "n_hot_factor": 1, "seed": 3},
                             job_id="c", status="failed")
    database = fixture_database.open()
    runs = database.runs("table2")
    assert [run.job_id for run in runs] == ["a", "b"]
    assert runs[0].coordinates["seed"] == 1
    assert runs[0].scene["sph"]["h_min"] == 0.025
    assert database.failed_jobs() == [("c", "failed", "broken")]


def test_campaign_cost_counts_done_jobs_and_their_span(fixture_database):
    for seed in (1, 2):
        fixture_database.add_run("table2", {"mach": "mach_1", "n_hot_factor": 1, "seed": seed},
                                 wall_time_s=30.0)
    database = fixture_database.open()
    [(campaign, jobs, job_time, start, end)] = database.campaign_cost()
    assert (campaign, jobs, job_time) == ("table2", 2, 60.0)
    assert database.distinct_runs() == (2, 60.0)
    assert database.solver_versions() == ["test+src.000000000000"]


def test_cells_group_seeds_and_give_mean_and_scatter(fixture_database):
    from conftest import drag_record
    from remora_study import loading
    for seed, r_eff in ((1, 0.1), (2, 0.2), (3, 0.3)):
        fixture_database.add_run("table2", {"mach": "mach_1", "n_hot_factor": 1, "seed": seed},
                                 drag=drag_record(r_eff=r_eff))
    [cell] = loading.cells(fixture_database.open().runs("table2"), "r_eff",
                           lambda run: run.drag["r_eff"]).values()
    assert math.isclose(cell.mean, 0.2)
    assert math.isclose(cell.scatter, 0.1)
