"""tools/dive/campaign.py: the grid and the aggregation of run summaries."""
import pytest

from dive import campaign, stats


def run(fell_back, error_m=0.1, pitch_deg=1.0, backup_s=0.0):
    return {"fallback_entries": [{"reason": "TRACKING_ERROR"}] if fell_back else [], "simulated_s": 600.0,
            "max_settled_error_m": error_m, "max_pitch_deg": pitch_deg, "lost_samples_reliable_topics": 0,
            "time_in_mode_s": {"NOMINAL": 600.0 - backup_s, "BACKUP": backup_s, "SAFE": 0.0}}


def test_grid_has_every_seed_at_every_scale():
    g = campaign.grid([0, 5], 3, first_seed=10)
    assert g == [(0, 10), (0, 11), (0, 12), (5, 10), (5, 11), (5, 12)]


def test_cell_counts_fallbacks_with_the_wilson_interval():
    summaries = [run(True, backup_s=60.0)] * 3 + [run(False)] * 17
    row = campaign.cell(4, summaries)
    assert (row["runs"], row["fallbacks"], row["p_fallback"]) == (20, 3, 0.15)
    assert row["p_fallback_95"] == list(stats.wilson_interval(3, 20))
    assert row["time_in_mode_fraction"]["BACKUP"] == pytest.approx(180.0 / 12000.0)


def test_aggregate_finds_where_control_is_lost():
    results = [(s, i, run(i < k)) for s, k in ((0, 0), (5, 2), (10, 10)) for i in range(10)]
    rows, crossing = campaign.aggregate(results)
    assert [r["scale"] for r in rows] == [0, 5, 10]
    assert [r["fallbacks"] for r in rows] == [0, 2, 10]
    # 0.2 at 5x, 1.0 at 10x: 50 % at 5 + 5 * (0.5 - 0.2) / 0.8.
    assert crossing["p50"] == pytest.approx(5 + 5 * 0.3 / 0.8)
    assert crossing["p50_low"] <= crossing["p50"] <= crossing["p50_high"]
    assert "P(fallback) reaches 50 %" in campaign.markdown(rows, crossing)


def batch_run(scale, seed, fell_back, reason="PREDICTION_ERROR", error_m=0.2, handed_over=True):
    """One run as `dive-sim campaign --json` writes it (services/dive-sim/campaign_command.cpp)."""
    return {"scale": scale, "seed": seed, "fell_back": fell_back, "handed_over": handed_over, "handover_s": 10.0,
            "first_fallback_s": 300.0 if fell_back else -1.0, "first_fallback_reason": reason if fell_back else "NONE",
            "final_mode": "BACKUP" if fell_back else "NOMINAL",
            "time_in_mode_s": {"NOMINAL": 500.0, "BACKUP": 100.0, "SAFE": 0.0} if fell_back else
            {"NOMINAL": 590.0, "BACKUP": 10.0, "SAFE": 0.0},
            "max_settled_error_m": error_m, "max_pitch_deg": 0.5, "simulated_s": 600.0}


def test_batch_runs_become_the_rows_of_a_lockstep_campaign():
    doc = {"runs": [batch_run(8, i, i < 3, reason="SATURATION" if i == 0 else "PREDICTION_ERROR") for i in range(10)]
           + [batch_run(0, i, False) for i in range(10)]}
    rows, crossing = campaign.aggregate(campaign.load_batch(doc))
    assert [r["scale"] for r in rows] == [0, 8]
    assert [r["fallbacks"] for r in rows] == [0, 3]
    assert rows[1]["p_fallback_95"] == list(stats.wilson_interval(3, 10))
    assert rows[1]["first_fallback_reasons"] == {"PREDICTION_ERROR": 2, "SATURATION": 1}
    assert rows[1]["time_in_mode_fraction"]["BACKUP"] == pytest.approx((3 * 100.0 + 7 * 10.0) / 6000.0)
    assert rows[0]["lost_samples"] is None  # batch runs lose no DDS samples: none to count
    assert crossing["p50"] is None  # 30 % at the top of the grid: never reached
    table = campaign.markdown(rows, crossing)
    assert "| - |" in table and "8x PREDICTION_ERROR 2, SATURATION 1" in table and "not within the grid" in table


def test_batch_run_that_never_got_the_planes_is_reported_not_counted():
    rows, _ = campaign.aggregate(campaign.load_batch({"runs": [batch_run(10, 1, False, handed_over=False),
                                                               batch_run(10, 2, False)]}))
    assert rows[0]["fallbacks"] == 0 and rows[0]["never_handed_over"] == 1
    assert "never handed the planes" in campaign.markdown(rows, {"p50": None, "p50_low": None, "p50_high": None})


def test_cell_gives_the_median_settled_error_an_interval():
    summaries = [run(False, error_m=e) for e in range(1, 11)]
    interval = campaign.cell(3, summaries)["settled_error_p50_95_m"]
    assert (interval["low"], interval["high"]) == (2, 9)  # x(2) .. x(9) of 10 (test_stats)


def test_dive_soak_campaign_batch_writes_the_report(tmp_path):
    import json
    import os
    import subprocess
    import sys
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "dive-soak")
    batch = tmp_path / "batch.json"
    batch.write_text(json.dumps({"source": "test", "wall_s": 1.0,
                                 "runs": [batch_run(s, i, s >= 5 and i < s) for s in (0, 5, 10) for i in range(10)]}))
    out = tmp_path / "report"
    r = subprocess.run([sys.executable, script, "campaign", "--batch", str(batch), "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (out / "campaign.png").stat().st_size > 0
    report = json.loads((out / "campaign.json").read_text())
    assert [row["fallbacks"] for row in report["rows"]] == [0, 5, 10]
    assert report["crossing"]["p50"] == pytest.approx(5.0)  # 0.5 reached exactly at 5x
    (tmp_path / "bad.json").write_text("{}")
    bad = subprocess.run([sys.executable, script, "campaign", "--batch", str(tmp_path / "bad.json")],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "not a dive-sim campaign JSON" in bad.stderr


def test_control_lost_counts_the_runs_the_law_never_flew():
    runs = [batch_run(14, 1, True), batch_run(14, 2, False, handed_over=False), batch_run(14, 3, False),
            batch_run(14, 4, False)]
    rows, crossing = campaign.aggregate(campaign.load_batch({"runs": runs}))
    assert (rows[0]["fallbacks"], rows[0]["control_lost"]) == (1, 2)
    assert rows[0]["p_control_lost_95"] == list(stats.wilson_interval(2, 4))
    assert crossing["lost_p50"] == 14  # 50 % at the only grid point
