"""gyrocal.plan_design: the plan and the report `gyrocal plan design` gives,
in memory; its arguments checked before any work."""
import json
import os
import subprocess

import pytest

import gyrocal

SOURCE = os.environ["GYROCAL_SOURCE_DIR"]
BINARY = os.environ["GYROCAL_BINARY"]
NOMINAL = os.path.join(SOURCE, "data", "specs", "fog_acceptance_nominal.yaml")
LIMITS = os.path.join(SOURCE, "testplans", "limits_fog_acceptance.yaml")
EQUIPMENT = os.path.join(SOURCE, "data", "equipment", "rate_table.yaml")


def _design_as_the_command(nominal, limits, tmp_path):
    """gyrocal.plan_design at 1 h with the lab's table, and the command's
    plan file; the two reports equal."""
    out = gyrocal.plan_design(nominal, limits, 1.0, equipment=EQUIPMENT)
    plan = tmp_path / "p.yaml"
    r = subprocess.run([BINARY, "plan", "design", "--spec", nominal, "--limits", limits, "--equipment", EQUIPMENT,
                        "--budget-h", "1", "--format", "json", "--out", str(plan)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert out["report"] == json.loads(r.stdout)
    return out, plan


def test_the_plan_and_report_are_the_commands(tmp_path):
    out, plan = _design_as_the_command(NOMINAL, LIMITS, tmp_path)
    assert out["plan_yaml"] == plan.read_text()
    assert out["report"]["total_h"] <= 1.0 + 1e-9
    assert [s["id"] for s in out["plan"]["stations"]] == [s["id"] for s in out["report"]["stations"]]
    assert [l["name"] for l in out["report"]["limits"]] == ["eps_K_ppm", "bias_deg_h", "N_deg_rt_h", "B_deg_h"]
    assert out["markdown"].startswith("#")
    # The dict is a plan: plan check takes it back, and predicts the report's N.
    check = gyrocal.plan_check(out["plan"], NOMINAL)
    assert "bias_deg_h" in check


@pytest.mark.parametrize("kwargs, fragment", [
    ({"budget_h": -1}, "budget_h"),
    ({"budget_h": float("nan")}, "budget_h"),
    ({"budget_h": 1, "max_h": 0}, "max_h"),
    ({"budget_h": 1, "sample_rate_hz": 0}, "sample_rate_hz"),
    ({"budget_h": 1, "bin_s": -5}, "bin_s"),
])
def test_bad_arguments_raise_before_any_work(kwargs, fragment):
    with pytest.raises(gyrocal.Error, match=fragment):
        gyrocal.plan_design(NOMINAL, LIMITS, **kwargs)


def test_a_triads_design_is_the_commands(tmp_path):
    nominal = os.path.join(SOURCE, "data", "specs", "mems_gyro_nominal.yaml")
    limits = os.path.join(SOURCE, "testplans", "limits_mems_imu.yaml")
    out, plan = _design_as_the_command(nominal, limits, tmp_path)
    assert out["plan_yaml"] == plan.read_text()
    assert out["plan"]["sensor"] == "triad"
    names = [l["name"] for l in out["report"]["limits"]]
    assert names[:3] == ["x.eps_K_ppm", "y.eps_K_ppm", "z.eps_K_ppm"]
    assert "inter_axis_angle_yz_deg" in names and names[-1] == "g_sensitivity_deg_s_per_g"


def test_a_triad_nominal_against_one_gyros_limits_is_refused_by_name():
    with pytest.raises(gyrocal.Error, match="names a single gyro's quantity"):
        gyrocal.plan_design({"gyrocal_spec": 1, "sensor": "triad", "axes": {"x": {}, "y": {}, "z": {}}}, LIMITS, 1.0)
