"""Shape validation: the paper's section IV ("Design validation using SOFA framework") in MuJoCo.

For one case (variant, bending plane, contraction, stiffness law) :func:`run_validation` sweeps
the bending servo over ``n_frames`` tendon displacements, lets the robot settle at each one,
reads the disk centres (the backbone points, base to tip) and compares them with the embodied
curve the design promises (a logarithmic spiral for the SECR, k < 1; a circular arc for the
CCECR, k = 1) and with two closed-form predictions. Reports are written by :func:`write_report`
(``report.json``, checked against ``report_schema.json`` first, atomic) and plotted by
:mod:`secr_env.analysis.figures`. :func:`run_all_cases` runs the paper's case grid.
``secr-env validate`` is registered by :func:`add_validate_parser`.

This module gathers the public names of the pipeline, whose modules each do one job and import
only the ones listed before them:

* :mod:`.fitting` (:mod:`.backbone_plane`, :mod:`.spiral_distance`, :mod:`.spiral_pole`,
  :mod:`.spiral_fit`, :mod:`.circle_fit`): plane, spiral and circle fits, geometry only;
* :mod:`.cases`: the accepted variants, contractions and stiffness laws, the grid's axes,
  :func:`case_name`;
* :mod:`.bending_plane`: the bending-plane frame (the report's ``*_plane_mm`` coordinates) and
  the rolling angles and backbone distances measured in it;
* :mod:`.sweep`: the quasi-static sweep that settles the simulated robot frame by frame (the
  choice of frames, settling and contraction slack is documented there);
* :mod:`.frame_report`: one frame's fits, closed-form predictions and state;
* :mod:`.schema`: ``report_schema.json`` and the ``jsonschema`` check of a report;
* :mod:`.report`: assembling the report and writing it atomically;
* :mod:`.pipeline`: :func:`run_validation` (argument checks, gravity choice);
* :mod:`.tables`: text and Markdown tables; :mod:`.case_grid`: :func:`run_all_cases`;
* :mod:`.validate_cli`: the command line.
"""

from __future__ import annotations

from secr_env.analysis.case_grid import run_all_cases
from secr_env.analysis.cases import (
    CASE_CONTRACTIONS,
    CASE_PLANES_DEG,
    CASE_VARIANTS,
    CONTRACTIONS,
    STIFFNESS_LAWS,
    VARIANTS,
    case_name,
)
from secr_env.analysis.pipeline import run_validation
from secr_env.analysis.report import write_report
from secr_env.analysis.schema import (
    SCHEMA_VERSION,
    check_report,
    load_schema,
    validate_against_schema,
)
from secr_env.analysis.tables import format_frame_table, format_summary_markdown
from secr_env.analysis.validate_cli import add_validate_parser

__all__ = [
    "CASE_CONTRACTIONS",
    "CASE_PLANES_DEG",
    "CASE_VARIANTS",
    "CONTRACTIONS",
    "SCHEMA_VERSION",
    "STIFFNESS_LAWS",
    "VARIANTS",
    "add_validate_parser",
    "case_name",
    "check_report",
    "format_frame_table",
    "format_summary_markdown",
    "load_schema",
    "run_all_cases",
    "run_validation",
    "validate_against_schema",
    "write_report",
]
