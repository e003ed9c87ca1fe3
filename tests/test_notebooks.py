"""Papermill runs of every notebook of the book, with assertions on what each computed.

The notebooks run once per session (fixture ``executed`` in conftest.py), each in a fresh
kernel and its own directory, at the book's full size, with the Table I runs shared
through the session's result cache. test_book.py builds the book from these runs.
"""

from __future__ import annotations

import json

import pytest
from notebook_support import ALL, NOTEBOOKS, assert_image_file, glued, html_outputs, images, run_notebook

pytestmark = pytest.mark.notebook


def test_every_notebook_has_a_parameters_cell_and_no_outputs():
    import nbformat

    assert len(ALL) >= 12, ALL
    for name in ALL:
        nb = nbformat.read(NOTEBOOKS / f"{name}.ipynb", as_version=4)
        tagged = [c for c in nb.cells if "parameters" in c.get("metadata", {}).get("tags", [])]
        assert len(tagged) == 1, f"{name}: needs exactly one cell tagged 'parameters'"
        for c in nb.cells:
            if c.cell_type == "code":
                assert not c.get("outputs") and c.get("execution_count") is None, f"{name} is committed with outputs"


def test_every_walk_through_page_has_three_exercises_with_hidden_solutions():
    import re

    import nbformat

    pages = {"system-model": 3, "slack-variables": 3, "taylor-bounds": 3, "dinkelbach": 3, "algorithm1": 3}
    # the reproduction pages: at least two "predict, then compute" exercises each
    pages |= dict.fromkeys(("figure1", "figures2-3", "figure4", "table1", "figure5", "local-optima"), 2)
    total = 0
    for name in ALL:
        text = "\n".join(
            c.source
            for c in nbformat.read(NOTEBOOKS / f"{name}.ipynb", as_version=4).cells
            if c.cell_type == "markdown"
        )
        exercises = re.findall(r"```\{exercise\}\n:label: (\S+)", text)
        hidden = set(re.findall(r"```\{solution(?:-start)?\} (\S+)\n:class: dropdown", text))
        for label in exercises:
            assert label in hidden, f"{name}: exercise {label} has no solution hidden in a dropdown"
        assert text.count("```{solution-start}") == text.count("```{solution-end}"), f"{name}: unbalanced solution"
        assert len(exercises) >= pages.get(name, 0), f"{name}: {len(exercises)} exercises"
        total += len(exercises)
    assert total >= 15, total


def test_system_model(executed):
    nb, _ = executed("system-model")
    g = glued(nb)
    assert g["noise_dbm"] == pytest.approx(-119.0, abs=1e-6)
    assert g["sinr_above_db"] == pytest.approx(20.0, abs=0.1)  # above s with the jammer at (0, 0)
    assert g["se_above"] == pytest.approx(6.65, abs=0.01)
    assert g["v_best"] == pytest.approx(30.0, abs=0.1) and g["p_best"] == pytest.approx(100.0, abs=0.1)
    assert g["p_vmin"] == pytest.approx(750.0 + 9.26e-4 * 27, rel=1e-6)
    assert g["ee_over_source"] > 10 * g["ee_straight"]
    # exercises: the minimum-power and maximum-range speeds, the 1/dt scaling, case 4's nearest jammer
    assert g["sm_ex_v_power"] == pytest.approx(30.0, abs=0.05)
    assert g["sm_ex_v_range"] == pytest.approx(39.5, abs=0.05)
    assert g["sm_ex_v_range_grid"] == pytest.approx(g["sm_ex_v_range"], abs=0.1)
    assert g["sm_ex_dt_ratio"] == pytest.approx(2.0, rel=0.02) and g["sm_ex_dt_ratio_phys"] == pytest.approx(
        1.0, rel=0.02
    )
    assert g["sm_ex_worst_jammer"] == 3 and g["sm_ex_sinr4_db"] < g["sinr_above_db"] - 5
    assert len(images(nb)) >= 3 and all(im.std() > 0.01 for im in images(nb))


def test_roadmap_prints_the_paper_constraint_list(executed):
    g = glued(executed("roadmap")[0])
    # the keys against the letter's list and the DCP certificate are asserted on the page itself (cell 8)
    assert g["rm_paper_vars"] == (9 + g["rm_M"]) * g["rm_N"] and g["rm_M"] == 3
    assert g["rm_cvxpy_vars"] == g["rm_paper_vars"] + g["rm_N"]  # Theta and the epigraph w[n]
    assert g["rm_clarabel_vars"] > g["rm_cvxpy_vars"]


def test_slack_variables_are_tight_at_the_converged_solution(executed):
    g = glued(executed("slack-variables")[0])
    assert g["slack_gap_max"] < 1e-3  # every slack equals what it stands for, within 0.1 %
    assert g["slack_first_tau_gap"] > 0.1  # but not after one solve far from the expansion point
    assert g["slack_fixed_point_move_m"] < 20.0
    assert g["slack_tau_min_over_vmin"] > 1.5 and g["slack_d_floor"] > 1.0  # (11b) and (21) are not tight
    assert g["sv_jensen_bad_tau"] == 0.0 and g["sv_jensen_bad_v"] > 10.0 and g["sv_concave_share"] > 5.0
    assert g["sv_ex17_diff_q"] < 0.05 and g["sv_ex17_diff_F"] < 1.0  # (17) is redundant in the EE problem
    assert g["sv_ex_hessian_min"] > 0
    assert "(14)" in g["sv_ex_loosest"] or "(11c)" in g["sv_ex_loosest"] or "(20)" in g["sv_ex_loosest"]


def test_taylor_bounds(executed):
    nb, _ = executed("taylor-bounds")
    g = glued(nb)
    assert g["lemma1_min_gap"] >= -1e-9 and g["lemma1_gap_at_f"] < 1e-9
    assert g["grad_err_rate"] < 1e-6 and g["grad_err_speed"] < 1e-6 and g["tb_ex_coef_err"] < 1e-6
    assert g["speed_bound_overlap"] == 0
    assert g["h2_ee_printed_case4"] < g["h2_ee_with_case4"]  # the printed (22) costs EE where a jammer is near
    assert abs(g["h2_effect_case1"]) < abs(g["h2_effect_case4"])
    assert g["tb_ex_gap_err"] < 1e-6 and g["tb_ex_printed_min_gap"] == pytest.approx(1e4, rel=1e-9)
    assert g["tb_ex_turn_3"] == 0.0 and 55.0 < g["tb_ex_turn_10"] < g["tb_ex_turn_30"] < 60.0
    assert len(images(nb)) >= 3


def test_dinkelbach(executed):
    g = glued(executed("dinkelbach")[0])
    assert g["dk_F_decreasing"] == "yes" and g["dk_F_convex"] == "yes"
    assert g["dk_last_F"] <= 10.0 and g["dk_inner"] >= 2
    assert g["dk_lambda_star"] > g["dk_lambda0"] and g["dk_first_F"] > 0
    assert g["dk_ratio_gap"] < 1e-6
    assert g["dk_ex_slope_err"] < 1e-3  # F'(lambda) = -D: Dinkelbach is Newton's method
    assert g["dk_ex_strict_inner"] >= g["dk_inner"] and g["dk_ex_strict_change"] < 1e-3


def test_algorithm1(executed):
    nb, _ = executed("algorithm1")
    g = glued(nb)
    assert g["a1_monotone"] == "yes"
    assert g["a1_ee"] >= 5.98  # the paper's Max EE, case 1
    assert g["a1_ee_physical"] == pytest.approx(0.5 * g["a1_ee"], rel=1e-9)
    assert g["a1_halfplane_violations"] == 0 and g["a1_max_turn"] < 180.0
    assert g["a1_ex_vars"] == 10 * 300  # (9 + M) N with M = 1
    assert g["a1_ex2_outer"] >= 1 and g["a1_ex2_turns"] > 0
    assert g["a1_ex_other_ee"] > 0 and g["a1_ex_other_diff"] >= 0
    anim = [h for h in html_outputs(nb) if "anim" in h and 'type="range"' in h]
    assert anim, "the animation (to_jshtml) with its controls is missing"
    assert anim[0].count("data:image/png;base64") >= g["a1_outer"]  # one frame per iterate, embedded


def test_figure1(executed):
    nb, workdir = executed("figure1")
    g = glued(nb)
    assert g["fig1_M"] == 3
    assert g["f1_ex_loud"] == 3 and g["f1_ex_loud_dist"] == pytest.approx(360.555, abs=1e-3)  # (300, 800) from s
    assert g["f1_ex_line_lo_x"] == pytest.approx(0.0, abs=3.0)  # the line's worst rate is above the jammer
    assert_image_file(workdir / "figure1.png")


def test_figures_2_and_3_and_the_claims_of_section_iv(executed):
    nb, workdir = executed("figures2-3")
    g = glued(nb)
    for k, T in ((1, 150.0), (2, 200.0)):
        # Max Throughput hovers near s at about v_min, arriving and leaving symmetrically
        assert g[f"thr_hover_speed_{k}"] == pytest.approx(3.0, abs=0.5)
        assert g[f"thr_time_near_{k}"] > 0.75 * T
        assert g[f"thr_arrive_{k}"] == pytest.approx(g[f"thr_leave_gap_{k}"], abs=1.0)
        # the EE designs fly at 20-40 m/s
        assert g[f"ee_share_20_40_{k}"] >= 70 and g[f"nj_share_20_40_{k}"] >= 90
        assert 20 <= g[f"ee_median_speed_{k}"] <= 40 and 20 <= g[f"nj_median_speed_{k}"] <= 40
        # Max EE stays closer to the source than Max EE without jamming
        assert g[f"ee_dist_{k}"] < g[f"nj_dist_{k}"]
    # the legs to and from s take the same time in both cases (Fig. 3's claim across cases)
    assert g["legs_same"] == ("Yes" if g["legs_spread"] <= 2.0 else "No") and g["legs_same"] == "Yes"
    assert g["closer"] == "Yes"
    assert g["thr_vmax_1"] <= g["vmax"] * (1 + 1e-6) and g["f23_ex_legs_bound"] <= g["thr_arrive_1"]
    assert g["f23_ex_T_solved"] == pytest.approx(g["f23_ex_T_predicted"], abs=3 * g["f23_ex_T_dt"])
    # under the printed (1) a slot moves at most v_max dt + a_max dt^2 / 2, so the bound is below gap / v_max
    assert g["f23_ex_legs_bound"] == pytest.approx(g["f23_ex_legs_gap"] / (100.0 + 5.0 * 0.5 / 2), rel=1e-9)
    assert g["f23_ex_legs_bound"] < g["f23_ex_legs_naive"]
    assert_image_file(workdir / "figure2.png")
    assert_image_file(workdir / "figure3.png")


def test_figure4(executed):
    nb, workdir = executed("figure4")
    g = glued(nb)
    assert g["ee_mean_x_4"] < g["ee_mean_x_3"] < g["ee_mean_x_2"]  # jammers on the right push Max EE left
    assert g["thr_dist_3"] < g["nj_dist_3"]
    assert g["nj_same_q"] <= 1e-9
    assert 0 < g["thr_legs_share_3"] < 100 and g["thr_near_dist_3"] <= 100
    assert g["f4_start"].startswith('start="auto"')
    assert_image_file(workdir / "figure4.png")


def test_table1_matches_the_paper(executed):
    nb, workdir = executed("table1")
    g = glued(nb)
    assert g["t1_failures"] == 0 and g["t1_failures_text"] == "none"
    rows = json.loads((workdir / "table1-out" / "table1.json").read_text())
    assert len(rows) == 12
    for r in rows:
        name = f"{r['algorithm']} case {r['case']}"
        assert abs(r["reldiff_table1_throughput_kbit"]) <= 0.10, name
        assert abs(r["reldiff_energy_j"]) <= 0.20, name
        assert abs(r["reldiff_average_speed"]) <= 0.15, name
        assert r["max_residual"] <= 1e-6, name
        if r["algorithm"] == "max-ee":
            assert r["ours_table1_energy_efficiency"] >= r["paper_table1_energy_efficiency"], name
    by = {(r["algorithm"], r["case"]): r for r in rows}
    for k in (1, 2, 3, 4):
        ee = [by[(a, k)]["ours_table1_energy_efficiency"] for a in ("max-ee", "max-ee-no-jamming", "max-throughput")]
        assert ee[0] > ee[1] > ee[2]
    energies = [by[("max-ee-no-jamming", k)]["ours_energy_j"] for k in (2, 3, 4)]
    assert max(energies) - min(energies) <= 1e-9 * energies[0]
    assert g["t1_max-ee_case2_table1_energy_efficiency"] == pytest.approx(
        by[("max-ee", 2)]["ours_table1_energy_efficiency"]
    )
    # two claims of Section IV, and Algorithm 1 as printed beside the default
    assert g["t1_thr_slower"] == "Yes" and g["t1_nj_neither"] == "Yes"
    assert g["t1_a1_beats_paper"] == "Yes" and g["t1_a1_order"] == "holds" and g["t1_a1_failures"] == 0
    assert g["t1_a1_default_worst"] >= -0.5  # every default run at least the printed run minus 0.5 %
    for k in (1, 2, 3, 4):
        assert g[f"t1_a1_ee{k}"] >= by[("max-ee", k)]["paper_table1_energy_efficiency"]
    # the printed algorithm ends below the default in every Max-EE case: part of the gain is the variant's
    assert 0 < g["t1_a1_below_min"] <= g["t1_a1_below_max"]
    assert 0 < g["t1_a1_variant_share_min"] <= g["t1_a1_variant_share_max"] < 100
    html = "".join(html_outputs(nb))
    assert f"{by[('max-ee', 2)]['ours_table1_energy_efficiency']:.2f}" in html and "6.34" in html
    assert html.count('class="table1"') >= 2  # the default table and Algorithm 1's


def test_figure5_and_its_claims(executed):
    nb, workdir = executed("figure5")
    g = glued(nb)
    assert g["f5_failed"] == 0
    assert g["f5_best_mean"] == "Yes" and g["f5_best_runs"] == "every"  # Max EE best everywhere
    assert g["f5_thr_slower"] == ("Yes" if g["f5_drop_thr"] < g["f5_drop_ee"] else "No")
    assert g["f5_drop_ee"] > g["f5_drop_thr"] > 0  # Max Throughput's EE falls slower with M (absolute)
    assert g["f5_nj_faster"] == "Yes" and g["f5_reldrop_nj"] > g["f5_reldrop_ee"]
    assert g["f5_ee_increasing_T"] == "rises"
    assert g["f5_gap_settles"] == "Yes"
    for alg in ("nj", "thr"):
        assert g[f"f5_gapstep_last_{alg}"] < g[f"f5_gapstep_first_{alg}"]  # the gap settles as T grows
    stable = max(g["f5_energy_spread_ee"], g["f5_energy_spread_thr"]) <= 5.0
    assert g["f5_energy_stable"] == ("Yes" if stable else "No")
    assert g["f5_ee_runs"] == g["f5_runs"] // 3 and 0 <= g["f5_guarantee_changed"] <= g["f5_ee_runs"]
    assert_image_file(workdir / "figure5.png")
    import csv

    rows = list(csv.DictReader(open(workdir / "figure5.csv")))
    assert len(rows) == g["f5_runs"] and {r["status"] for r in rows} == {"optimal"}
    changed = [r for r in rows if r["algorithm"] == "max-ee" and r["guarantee_changed"] == "True"]
    assert len(changed) == g["f5_guarantee_changed"]
    # panel a at M = 1 and panel b at T = T_a are the same runs, counted once
    assert g["f5_repeated"] == g["f5_draws"] * 3 and g["f5_distinct"] == g["f5_runs"] - g["f5_repeated"]
    assert g["f5_ex_pm_ee_drop_1"] > 0 and g["f5_ex_pm_nj_drop_1"] > 0  # twice the jamming power costs EE


def test_local_optima_gallery(executed):
    nb, _ = executed("local-optima")
    g = glued(nb)
    assert g["lo_starts"] >= 4 and g["lo_distinct"] >= 2
    assert g["lo_none_worse"] == "none"  # SCA never ends below its start
    assert 0 <= g["lo_ex_swapped"] <= g["lo_ex_pairs"] == g["lo_starts"] * (g["lo_starts"] - 1) // 2
    assert g["lo_ex_swapped"] + g["lo_ex_kept"] + g["lo_ex_ties"] == g["lo_ex_pairs"]
    assert g["lo_best_ee"] > g["lo_worst_ee"] and g["lo_spread"] > 0
    assert len(images(nb)) >= 1


def test_modelling_choices(executed):
    g = glued(executed("modelling-choices")[0])
    assert g["n1_with_dt"] > g["n1_best"] > g["n1_per_slot"]  # Table I sums R[n], not dt R[n]
    assert g["n1_ee_fine"] / g["n1_ee_coarse"] == pytest.approx(4.0, rel=0.1)  # Table I's EE scales as 1/dt
    assert g["n1_phys_fine"] == pytest.approx(g["n1_phys_coarse"], rel=0.05)
    assert g["n2_over_max"] > 1.0  # the printed (22) overstates the jamming at its own expansion point
    assert g["n3_free_dk"] < -1000 and g["n3_free_v1"] > g["n3_free_vN"] and g["n3_free_ee"] > g["n3_fixed_ee"]
    assert abs(g["n3_fixed_dk"]) < 1.0
    assert g["n4_printed"] < 1e-6 and g["n4_other"] > 0.5
    assert g["n4_other"] <= g["n4_bound"] * (1 + 1e-6)  # the overstatement a[n] dt^2 is at most a_max dt^2
    # the physical kinematics: every Table I run feasible for its own kinematics, both EEs shown
    assert g["n4_phys_feasible"] == "yes" and g["n4_phys_max_residual"] <= 1e-6
    assert g["n4_ee_diff_max"] < 10.0
    for k in (1, 2, 3, 4):
        assert g[f"n4_ee_phys_case{k}"] > 0 and g[f"n4_ee_paper_case{k}"] > 0
    for k in (2, 3):
        assert g[f"n5_case{k}_default"] >= max(g[f"n5_case{k}_straight"], g[f"n5_case{k}_over-source"]) * (1 - 1e-9)
    assert g["n5_odd_line"] < g["n5_odd_nj"]  # a poor start ends below a benchmark...
    assert g["n5_odd_guarded"] >= g["n5_odd_nj"] and g["n5_odd_default"] >= g["n5_odd_nj"]  # ...the guarantee does not
    assert g["n6_energy_spread"] <= 1e-6
    assert g["n7_ours_bad"] == 0 and g["n7_subproblems"] > 20


def test_a_notebook_that_raises_fails_with_the_cells_error(tmp_path):
    import nbformat

    nb = nbformat.read(NOTEBOOKS / "figure1.ipynb", as_version=4)
    nb.cells.insert(3, nbformat.v4.new_code_cell("raise RuntimeError('broken on purpose')"))
    broken = tmp_path / "broken.ipynb"
    nbformat.write(nb, broken)
    with pytest.raises(pytest.fail.Exception, match=r"broken.ipynb: cell \d+ raised RuntimeError: broken on purpose"):
        run_notebook(broken, tmp_path / "run")


def test_explorer_notebook_runs_and_compares_the_refilled_pool_with_kernels_on_demand(executed):
    from ueejam.classroom.records import load_records

    nb, _ = executed("explorer")
    assert images(nb), "the explorer notebook shows the default result as a figure in the static book"
    g = glued(nb)
    real = {r["spares"]: r for r in load_records() if r["behaviour"] == "real" and r["spares"] is not None}
    refill, on_demand = real[max(real)], real[0]
    assert g["real_spares"] == refill["spares"] > 0
    assert g["real_first"] == refill["first_page"]["p95"] and g["real_od_first"] == on_demand["first_page"]["p95"]
    assert g["real_errors"] == refill["errors"] and g["real_od_errors"] == on_demand["errors"]
    assert g["real_loads"] == refill["students"] + refill["reloads"] + refill["tabs"]
    assert (g["real_reload"], g["real_arrival"]) == (refill["first_reload"]["p95"], refill["first_arrival"]["p95"])
    sooner = (refill["errors"], refill["first_page"]["p95"]) < (on_demand["errors"], on_demand["first_page"]["p95"])
    assert g["real_sooner"] == ("the refilled pool" if sooner else "the kernels started on demand")
    assert 0 <= g["real_runs_met"] <= g["real_runs_n"] == len(refill["runs"])  # every run counted, not the median


def test_robust_chapter_and_the_claims_of_issue_11(executed):
    """Beyond the paper: case 3 with jammers in disks, the done-when claims of issue 11."""
    nb, _ = executed("robust")
    g = glued(nb)
    assert g["rb_mc_radius"] == 100.0 and g["rb_mc_n"] >= 1000
    # the bound: a global under-estimator, tight at the expansion point
    assert g["rb_bound_min_gap"] >= -1e-12 and g["rb_bound_gap_at_f"] < 1e-9
    # r = 0 is the paper: today's Max EE to 1e-6 relative
    assert g["rb_r0_reldiff"] <= 1e-6
    # every sampled placement does at least as well as the worst case (both designs)
    assert g["rb_mc_margin_robust"] >= 0 and g["rb_mc_margin_paper"] >= 0
    # the robust design's worst-case EE and its sampled minimum are above the paper design's
    assert g["rb_mc_worst_robust"] > g["rb_mc_worst_paper"]
    assert g["rb_mc_min_robust"] > g["rb_mc_min_paper"]
    assert g["rb_mc_min_robust"] >= g["rb_ex_static_min"] >= g["rb_mc_worst_robust"]  # exercise 2's ordering
    assert g["rb_ex_convex_violation"] <= 1e-6
    # issue 24: disks under the urban LoS/NLoS channel (the notebook asserts the Monte Carlo check itself)
    assert g["rb_los_nearest_gap"] >= -1e-12 and g["rb_los_bound_excess"] <= 1e-9
    assert g["rb_los_margin_robust"] >= 0 and g["rb_los_worst_robust"] > g["rb_los_worst_paper"]
    # rb-ex-case4 compares with case 3 at the exercise's slots: the same runs as rb-ex-mu's default threshold
    assert g["rb_ex4_price3"] == pytest.approx(g["rb_ex_mu_price_loose"], abs=1e-12)
    assert g["rb_ex4_gain3"] == pytest.approx(g["rb_ex_mu_gain_loose"], abs=1e-12)
    assert len(images(nb)) >= 3 and all(im.std() > 0.01 for im in images(nb))


def test_los_nlos_chapter(executed):
    """The LoS/NLoS channel: the design for it beats the free-space design flown in it, in every Table I case."""
    nb, _ = executed("los-nlos")
    g = glued(nb)
    for k in (1, 2, 3, 4):
        assert g[f"ee_ch_{k}"] >= g[f"ee_fs_{k}"], k  # EE under the channel: its own design against the paper's
        assert g[f"feasible_{k}"] == 1, k  # eqs. (1)-(7) to 1e-6 for both trajectories
    assert g["climb_monotone"] == "True" and g["climb_steps"] >= 3
    for env in ("suburban", "urban", "dense_urban", "highrise"):  # the footnote's 95 % at 2 km and 80 m
        assert g[f"fn_p_{env}"] < 95.0, env
    assert g["fn_above_highrise"] < 95.0 and g["fn_h_highrise"].startswith("no height")
    assert int(g["fn_h_suburban"].removesuffix(" m")) > 80
    assert g["gap_src"] >= -1e-6 and g["gap_jam"] >= -1e-6  # the plotted bounds hold on a fine grid
    assert g["above_min_env"] == "high-rise" and g["above_min"] < 90 < g["above_next"]  # LoS straight above a node
    assert g["n_less_energy"] <= g["n_cases"] and g["n_more_thr"] <= g["n_cases"]
    assert 0 <= g["hr_strict"] <= g["n_cases"] and g["hr_gain_min"] >= -1e-9  # the high-rise exercise
    assert 0 < g["r95"] < 2000.0
    assert len(images(nb)) >= 4
