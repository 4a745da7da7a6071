"""Shape validation pipeline (secr_env.analysis.validate and the modules behind it): physics,
report, schema, files, figures, CLI."""

from __future__ import annotations

import argparse
import functools
import json
import math
import re
import subprocess
import sys

import jsonschema
import numpy as np
import pytest

from secr_env.analysis import validate, validate_cli
from secr_env.analysis.case_grid import run_all_cases
from secr_env.analysis.pipeline import run_validation
from secr_env.analysis.report import _trend, write_report
from secr_env.analysis.schema import check_report, load_schema, validate_against_schema

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
# Material-law runs: a 10 s hold keeps each case around a second; frames that need longer (the
# tip joints pressed into their notch limits chatter, see the module docstring) are reported as
# unsettled, which these consistency checks accept.
MATERIAL_SETTLE_S = 10.0


@functools.cache
def _report(variant, stiffness="material", contraction="none", plane=0.0, n_frames=2):
    settle = 30.0 if stiffness == "uniform" else MATERIAL_SETTLE_S
    return run_validation(
        variant,
        plane_angle_deg=plane,
        contraction=contraction,
        stiffness=stiffness,
        n_frames=n_frames,
        settle_s=settle,
    )


def _walk_numbers(value, path="$"):
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _walk_numbers(v, f"{path}.{k}")
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _walk_numbers(v, f"{path}[{i}]")
    elif isinstance(value, float):
        yield path, value


# ----------------------------------------------------------------------------------------------
# Uniform law: the idealised embodied curves
# ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("variant", ["secr", "secr_planar"])
def test_uniform_secr_is_a_log_spiral_with_the_rolling_disk_growth_rate(variant):
    r = _report(variant, "uniform", n_frames=3)
    assert r["case"]["gravity"] is False  # auto: the idealised model has no gravity
    assert r["case"]["curve"] == "log_spiral"
    k = r["robot"]["k"]
    for f in r["frames"]:
        assert f["settled"]
        assert f["fit"]["mean_deviation_mm"] < 0.1
        psi = float(np.mean(f["rolling_angles_rad"]))
        assert psi == pytest.approx(f["psi_mean_rad"])
        # In the notch plane the relative disk rotation is the hinge sum about y.
        hinges = np.asarray(f["hinge_rolling_angles_rad"])
        np.testing.assert_allclose(f["rolling_angles_rad"], hinges[:, -1], atol=1e-6)
        if hinges.shape[1] == 2:  # the fast model has the y axis only
            assert np.abs(hinges[:, 0]).max() < 1e-6
        assert psi > 0.05  # every frame really bends (towards the tendon)
        assert f["fit"]["b"] == pytest.approx(math.log(k) / psi, rel=0.02)
        assert f["b_analytic"] == pytest.approx(math.log(k) / psi)
        # Equal angles: the closed-form chain reproduces the simulated centres.
        assert f["psi_std_rad"] < 1e-3
        assert f["analytic"]["max_deviation_mm"] < 0.1
        assert f["embodied"]["max_deviation_mm"] < 0.1
    # More pull, more curl.
    psis = [f["psi_mean_rad"] for f in r["frames"]]
    assert np.all(np.diff(psis) > 0)
    assert r["profile"]["trend"]["direction"] == "flat"  # deviation at round-off level


@pytest.mark.parametrize(
    ("profile", "direction"),
    [([1, 1, 2, 3, 4, 5], "increasing"), ([5, 4, 3, 2, 1, 1], "decreasing"),
     ([2, 2.1, 1.9, 2, 2.05, 2], "flat"), ([0, 0.001, 0, 0, 0.002, 0.004], "flat")],
)  # fmt: skip
def test_trend_direction(profile, direction):
    t = _trend(np.arange(6) * 25.0, np.asarray(profile, dtype=float))
    assert t["direction"] == direction
    assert (t["slope_mm_per_100mm"] > 0) == (direction == "increasing") or direction == "flat"


@pytest.mark.parametrize("variant", ["ccecr", "ccecr_planar"])
def test_uniform_ccecr_is_a_circle_of_the_rolling_disk_radius(variant):
    r = _report(variant, "uniform", n_frames=3)
    assert r["case"]["curve"] == "circle"
    d = 2.0 * r["robot"]["rolling_radii_mm"][0] * 1e-3  # k = 1: d = 2 r
    for f in r["frames"]:
        assert f["settled"]
        assert f["fit"]["mean_deviation_mm"] < 0.1
        assert f["fit_three_point"]["mean_deviation_mm"] < 0.1
        expected = d / (2.0 * math.sin(f["psi_mean_rad"] / 2.0))  # eq. (19)
        assert f["fit"]["radius_m"] == pytest.approx(expected, rel=0.01)
        assert f["fit_three_point"]["radius_m"] == pytest.approx(expected, rel=0.01)
        assert f["b_analytic"] is None and f["fit"]["b"] is None


# ----------------------------------------------------------------------------------------------
# Material law: the case grid's consistency
# ----------------------------------------------------------------------------------------------

# Both variants x every contraction x the notch plane and the worst arbitrary plane (45 deg;
# 30 deg lies between them and only runs in the full grid), 2 frames each (lowest and highest
# command): 12 runs of about a second.
MATERIAL_CASES = [
    (v, c, p) for v in ("secr", "ccecr") for c in ("none", "half", "full") for p in (0.0, 45.0)
]


@pytest.mark.parametrize(("variant", "contraction", "plane"), MATERIAL_CASES)
def test_material_law_report_is_finite_and_consistent(variant, contraction, plane):
    r = _report(variant, "material", contraction, plane)
    assert r["case"]["gravity"] is True  # auto: the paper's SOFA runs had gravity
    assert validate_against_schema(r, load_schema()) == []
    for path, x in _walk_numbers(r):
        assert math.isfinite(x), path
    n = r["robot"]["n_disks"]
    frames = r["frames"]
    assert len(frames) == 2
    for f in frames:
        for fit in (f["fit"], f["fit_three_point"]):
            if fit is None:
                continue
            dev = np.asarray(fit["deviation_mm"])
            assert dev.shape == (n,)
            assert fit["max_deviation_mm"] >= fit["mean_deviation_mm"] >= 0.0
            assert fit["mean_deviation_mm"] == pytest.approx(dev.mean())
            assert fit["max_deviation_mm"] == pytest.approx(dev.max())
        assert len(f["distance_from_base_mm"]) == n and len(f["centers_m"]) == n
        assert len(f["rolling_angles_rad"]) == n - 1
        assert np.all(np.diff(f["distance_from_base_mm"]) > 0)
        assert f["analytic"]["max_deviation_mm"] >= f["analytic"]["mean_deviation_mm"] >= 0.0
        assert f["tendon_displacement_m"] == pytest.approx(
            r["robot"]["pulley_radius_m"] * f["servo_command_rad"]
        )
        assert f["psi_mean_rad"] > 0.0
        assert f["oscillation_mm"] >= 0.0 and (f["oscillation_mm"] == 0.0) == f["settled"]
    # Averages are the means over frames; the profile is the per-disk mean across frames.
    a = r["averages"]
    assert a["mean_deviation_mm"] == pytest.approx(
        np.mean([f["fit"]["mean_deviation_mm"] for f in frames])
    )
    assert a["max_deviation_mm"] == pytest.approx(
        np.mean([f["fit"]["max_deviation_mm"] for f in frames])
    )
    assert a["max_deviation_mm"] >= a["mean_deviation_mm"] >= 0.0
    assert a["frames_settled"] == sum(f["settled"] for f in frames)
    np.testing.assert_allclose(
        r["profile"]["mean_deviation_mm"], np.mean([f["fit"]["deviation_mm"] for f in frames], 0)
    )
    assert len(r["profile"]["distance_from_base_mm"]) == n
    # Commands increase; the robot bends further at the higher one.
    assert frames[1]["servo_command_rad"] > frames[0]["servo_command_rad"]
    assert frames[1]["psi_mean_rad"] > frames[0]["psi_mean_rad"]
    stage = r["contraction_stage"]
    radii = np.asarray(r["robot"]["rolling_radii_mm"])
    max_joint = r["params"]["contraction_ratio"] * (radii[:-1] + radii[1:])
    if contraction == "none":
        assert stage is None
        # Only the bending tendon compresses the bridges (up to ~25 % of the stop, at the tip).
        for f in frames:
            assert np.all(np.asarray(f["contraction_mm"]) < 0.5 * max_joint)
    else:
        end = r["robot"]["contraction_end_disk"]
        assert (end == n - 1) if contraction == "full" else (1 <= end < n - 1)
        joints = np.asarray(stage["contraction_mm"])
        # The joints the tendons span close by most of their travel; the others stay at length.
        assert np.all(joints[:end] > 0.5 * max_joint[:end])
        assert np.all(np.abs(joints[end:]) < 0.05)
        assert stage["bend_tendon_slack_mm"] > 0.5 * stage["total_contraction_mm"]


def test_full_contraction_shortens_more_than_half():
    for variant in ("secr", "ccecr"):
        half = _report(variant, "material", "half", 0.0)["contraction_stage"]
        full = _report(variant, "material", "full", 0.0)["contraction_stage"]
        assert full["total_contraction_mm"] > 1.5 * half["total_contraction_mm"]


# ----------------------------------------------------------------------------------------------
# Report file, schema and figures
# ----------------------------------------------------------------------------------------------


def test_report_json_matches_schema_and_figures_are_pngs(tmp_path):
    report = _report("ccecr", "material", "half", 45.0)
    written = write_report(report, tmp_path / "out", figures=True)
    names = [p.name for p in written]
    assert names == ["report.json", "bending.png", "axis_curves.png", "deviation.png"]
    loaded = json.loads((tmp_path / "out" / "report.json").read_text())
    assert loaded == json.loads(json.dumps(report))
    schema = load_schema()
    assert validate_against_schema(loaded, schema) == []
    # Plain draft 2020-12 agrees (the check only adds finite numbers and int integers).
    jsonschema.Draft202012Validator.check_schema(schema)
    jsonschema.validate(loaded, schema)
    for p in written[1:]:
        data = p.read_bytes()
        assert len(data) > 1000 and data.startswith(PNG_SIGNATURE)
    # Nothing but the four files: no temporary file of the atomic writes is left behind.
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == sorted(names)


@pytest.mark.parametrize(
    ("mutate", "match"),
    [
        (lambda r: r.pop("averages"), r"\$: 'averages' is a required property \(required\)"),
        (
            lambda r: r["frames"][0]["fit"].update(mean_deviation_mm=-1.0),
            r"\$\.frames\[0\]\.fit\.mean_deviation_mm: -1\.0 is less than the minimum of 0",
        ),
        (
            lambda r: r["frames"][0].update(settled="yes"),
            r"\$\.frames\[0\]\.settled: 'yes' is not of type 'boolean'",
        ),
        (
            lambda r: r["averages"].update(max_deviation_mm=float("nan")),
            r"\$\.averages\.max_deviation_mm: non-finite number nan",
        ),
        (
            lambda r: r["frames"][0]["fit"]["deviation_mm"].__setitem__(1, float("inf")),
            r"\$\.frames\[0\]\.fit\.deviation_mm\[1\]: non-finite number inf",
        ),
        (
            lambda r: r["case"].update(contraction="quarter"),
            r"\$\.case\.contraction: 'quarter' is not one of \['none', 'half', 'full'\]",
        ),
        (
            lambda r: r["frames"][0]["centers_m"].__setitem__(0, [0.0, 1.0]),
            r"\$\.frames\[0\]\.centers_m\[0\]: .* \(minItems\)",
        ),
        (
            lambda r: r["robot"].update(n_disks=float(r["robot"]["n_disks"])),
            r"\$\.robot\.n_disks: \d+\.0 is not of type 'integer'",
        ),
    ],
)
def test_invalid_report_is_rejected_before_writing(tmp_path, mutate, match):
    report = json.loads(json.dumps(_report("secr", "uniform", n_frames=3)))
    mutate(report)
    with pytest.raises(ValueError, match=match):
        write_report(report, tmp_path)
    assert not (tmp_path / "report.json").exists()
    with pytest.raises(ValueError, match=match):
        check_report(report)
    assert any(re.match(match, e) for e in validate_against_schema(report, load_schema()))
    if "non-finite" in match or "integer" in match:
        return  # plain draft 2020-12 accepts NaN and inf (Python floats) and 1.0 as an integer
    assert not jsonschema.Draft202012Validator(load_schema()).is_valid(report)


def test_schema_check_lists_every_violation_and_refuses_a_bad_schema():
    report = json.loads(json.dumps(_report("secr", "uniform", n_frames=3)))
    for f in report["frames"]:
        f["settled"] = "yes"
        f["index"] += 0.5
    errors = validate_against_schema(report, load_schema())
    assert len(errors) == 2 * len(report["frames"])
    with pytest.raises(ValueError, match=r"\$\.frames\[2\]\.index: 2\.5 is not of type 'integer'"):
        check_report(report)
    # A sub-schema with the $defs it refers to, and a path prefix for the messages.
    defs = load_schema()["$defs"]
    errors = validate_against_schema([[1.0, 2.0]], defs["points3"], "x", defs)
    assert errors == ["x[0]: [1.0, 2.0] is too short (minItems)"]
    with pytest.raises(ValueError, match="invalid JSON Schema"):
        validate_against_schema({}, {"type": 3})


def test_failed_write_leaves_no_partial_file_and_keeps_the_old_one(tmp_path):
    good = _report("secr", "uniform", n_frames=3)
    # Serialisation fails half-way (an object json cannot encode, deep in the report).
    bad = json.loads(json.dumps(good))
    bad["params"]["unencodable"] = object()
    with pytest.raises(TypeError):
        write_report(bad, tmp_path)
    assert list(tmp_path.iterdir()) == []  # neither report.json nor a temporary file
    # A later failure leaves the previous complete report untouched.
    write_report(good, tmp_path)
    before = (tmp_path / "report.json").read_bytes()
    with pytest.raises(TypeError):
        write_report(bad, tmp_path)
    assert (tmp_path / "report.json").read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report.json"]
    # An output "directory" that is a file cannot be written at all.
    blocker = tmp_path / "blocker"
    blocker.write_text("x")
    with pytest.raises(OSError):
        write_report(good, blocker / "sub")
    assert blocker.read_text() == "x"


def test_validation_does_not_import_matplotlib_until_figures_are_asked_for():
    code = (
        "import sys; sys.modules['matplotlib'] = None\n"  # any matplotlib import would fail
        "from secr_env.analysis import validate as va\n"
        "assert 'jsonschema' not in sys.modules\n"  # imported by the first report check
        "r = va.run_validation('ccecr', stiffness='uniform', n_frames=1, settle_s=2.0)\n"
        "va.check_report(r)\n"
        "print('ok', len(r['frames']))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "ok 1"


def test_failed_figure_write_leaves_no_partial_png(tmp_path, monkeypatch):
    from matplotlib.figure import Figure

    from secr_env.analysis import figures

    def broken_savefig(self, fname, **kwargs):
        with open(fname, "wb") as f:
            f.write(PNG_SIGNATURE + b"trunc")  # partial file, then the disk fills up
        raise OSError("No space left on device")

    monkeypatch.setattr(Figure, "savefig", broken_savefig)
    with pytest.raises(OSError, match="No space"):
        figures.make_figures(_report("secr", "uniform", n_frames=3), tmp_path)
    assert list(tmp_path.iterdir()) == []


# ----------------------------------------------------------------------------------------------
# Command line and case grid
# ----------------------------------------------------------------------------------------------


def _parser():
    parser = argparse.ArgumentParser(prog="secr-env")
    validate.add_validate_parser(parser.add_subparsers(dest="command", required=True))
    return parser


def test_cli_validate_writes_report_and_figures_and_prints_table(tmp_path, capsys):
    out = tmp_path / "ccecr"
    args = _parser().parse_args(
        "validate --variant ccecr --stiffness uniform --frames 2 --plane-angle 30 --out".split()
        + [str(out)]
    )
    assert args.func is validate_cli._cmd_validate
    assert args.func(args) == 0
    text = capsys.readouterr().out
    assert "ccecr-none-30deg" in text and "radius mm" in text and "2/2 frames settled" in text
    report = json.loads((out / "report.json").read_text())
    assert report["case"]["plane_angle_deg"] == 30.0 and len(report["frames"]) == 2
    assert report["averages"]["mean_deviation_mm"] < 0.1  # k = 1 bends exactly in any plane
    for name in ("bending.png", "axis_curves.png", "deviation.png"):
        assert (out / name).read_bytes().startswith(PNG_SIGNATURE)


def test_cli_needs_a_variant_or_all(tmp_path):
    args = _parser().parse_args(["validate", "--out", str(tmp_path)])
    with pytest.raises(ValueError, match="variant"):
        args.func(args)


def test_run_all_cases_writes_cases_and_markdown_summary(tmp_path):
    summary = run_all_cases(
        tmp_path,
        variants=["ccecr"],
        contractions=["none"],
        planes_deg=[0.0, 45.0],
        stiffness="uniform",
        n_frames=2,
        figures=False,
    )
    assert [c["case"] for c in summary["cases"]] == ["ccecr-none-0deg", "ccecr-none-45deg"]
    md = (tmp_path / "summary.md").read_text()
    assert md.startswith("| case |") and md.count("\n") == 4  # header, rule, two rows
    assert json.loads((tmp_path / "summary.json").read_text())["markdown"] == md.strip()
    for case in summary["cases"]:
        assert case["error"] is None and case["mean_deviation_mm"] < 0.1
        assert (tmp_path / case["case"] / "report.json").is_file()


def test_validate_reexports_the_public_names_of_the_pipeline_modules():
    import importlib

    homes = {
        "case_grid": ["run_all_cases"],
        "cases": [
            "CASE_CONTRACTIONS", "CASE_PLANES_DEG", "CASE_VARIANTS", "CONTRACTIONS",
            "STIFFNESS_LAWS", "VARIANTS", "case_name",
        ],
        "pipeline": ["run_validation"],
        "report": ["write_report"],
        "schema": ["SCHEMA_VERSION", "check_report", "load_schema", "validate_against_schema"],
        "tables": ["format_frame_table", "format_summary_markdown"],
        "validate_cli": ["add_validate_parser"],
    }  # fmt: skip
    assert sorted(validate.__all__) == sorted(n for names in homes.values() for n in names)
    for module, names in homes.items():
        home = importlib.import_module(f"secr_env.analysis.{module}")
        for name in names:
            assert getattr(validate, name) is getattr(home, name), name


# ----------------------------------------------------------------------------------------------
# Bad input
# ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"variant": "octopus"}, "variant"),
        ({"variant": 3}, "variant"),
        ({"contraction": "quarter"}, "contraction"),
        ({"stiffness": "soft"}, "stiffness"),
        ({"n_frames": 0}, "n_frames"),
        ({"n_frames": 2.5}, "n_frames"),
        ({"n_frames": True}, "n_frames"),
        ({"plane_angle_deg": float("nan")}, "plane_angle_deg"),
        ({"plane_angle_deg": float("inf")}, "plane_angle_deg"),
        ({"plane_angle_deg": 400.0}, "plane_angle_deg"),
        ({"plane_angle_deg": "45"}, "plane_angle_deg"),
        ({"settle_s": 0.0}, "settle_s"),
        ({"travel": (0.8, 0.2)}, "travel"),
        ({"travel": (0.0, 0.5)}, "travel"),
        ({"gravity": "yes"}, "gravity"),
        ({"robot_overrides": {"gravity": True}}, "robot_overrides"),
        ({"robot_overrides": {"bogus": 1}}, "bogus"),
    ],
)
def test_bad_input_raises_value_error_naming_the_argument(kwargs, match):
    args = {"variant": "secr", **kwargs}
    with pytest.raises(ValueError, match=match):
        run_validation(args.pop("variant"), **args)


def test_bad_grid_raises_before_running(tmp_path):
    with pytest.raises(ValueError, match="contractions"):
        run_all_cases(tmp_path, contractions=["none", "most"])
    assert list(tmp_path.iterdir()) == []


def test_fast_model_validates_only_its_notch_plane_without_contraction():
    for kwargs in ({"plane_angle_deg": 30.0}, {"contraction": "half"}):
        with pytest.raises(ValueError, match="secr_planar"):
            run_validation("secr_planar", n_frames=1, settle_s=1.0, **kwargs)
