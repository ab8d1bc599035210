"""Case studies and workflows, one layer above the wheelset model.

:mod:`dfhunt.wheelset` is the model — parameters, profiles, describing functions,
limit cycles, exact orbits — and stays a library: it never imports from here.  This
layer composes its public functions into the questions a study asks, with the
study's own assumptions documented where they are made:

* :mod:`.law_brand` — the Law & Brand flange-contact study (report Appendix B):
  cubic profiles with and without the flange, contact and climb speeds;
* :mod:`.law_brand_orbits` — the same study against exact periodic orbits;
* :mod:`.parameter_studies` — the report's parameter studies (Section 6): the
  critical-speed curve and its peak for every value of one or more parameters, the
  closed form vectorized over the whole family;
* :mod:`.assessment` — the stability assessment of a wheelset on a profile: the
  linear and nonlinear critical speeds with their meaning, by each conicity
  describing function and, on request, from exact periodic orbits (:mod:`.exact`);
* :mod:`.conclusions` — the report's conclusions from its parameter studies as
  checkable statements, evaluated with either describing function and exact orbits;
* :mod:`.fleet` (a package) — :func:`assess_fleet`, the assessment of many wheel profiles
  (serial, on a local Dask cluster or on a user's one), resumable; one row per profile
  (:func:`assess_profile`), the result and its files (:class:`FleetResult`), and a synthetic
  fleet of worn S1002 wheels for tests, notebooks and benchmarks (:func:`synthetic_fleet`);
* :mod:`.bifurcation` — the bifurcation diagrams of one model by each conicity
  describing function, checked (:func:`bifurcation_analysis`, ``dfhunt bifurcation``);
* :mod:`.orbits` — exact orbits of one model at some speeds or along their branch, with the
  verdicts (:func:`orbit_analysis`, ``dfhunt orbit``);
* :mod:`.reproduction` — the report's analysis (Sections 3, 4, Appendix C) as one result,
  :func:`reproduce_report` (``dfhunt report``); :mod:`.formatting` — the text summaries.

Dask and pyarrow are imported only when a fleet runs on a cluster or writes Parquet.
"""

from .assessment import StabilityAssessment, assess, params_for_contact
from .bifurcation import BifurcationAnalysis, bifurcation_analysis
from .orbits import ORBIT_COLUMNS, OrbitAnalysis, orbit_analysis
from .conclusions import CONCLUSIONS, ConclusionTable, report_conclusions
from .exact import ExactSpeeds, exact_fold, exact_speeds
from .law_brand import (
    LAW_BRAND_A1,
    LAW_BRAND_A3,
    LAW_BRAND_CLEARANCE,
    LAW_BRAND_FLANGE_STIFFNESS,
    LAW_BRAND_MAX_AMPLITUDE,
    FlangeCase,
    FlangeStudy,
    flange_branch_speeds,
    flange_study,
    law_brand_profile,
)
from .fleet import (
    FleetProgress,
    FleetResult,
    FleetSettings,
    WearParameters,
    assess_fleet,
    assess_profile,
    expand_wheel_paths,
    fleet_settings,
    read_fleet_results,
    synthetic_fleet,
    worn_s1002,
)
from .reproduction import ReportReproduction, reproduce_report
from .law_brand_orbits import (
    FlangeBranchComparison,
    compare_flange_branch,
    exact_flange_branch,
    flange_branch_accuracy,
)
from .parameter_studies import (
    REPORT_STUDIES,
    ROW_KEYS,
    ParameterStudy,
    SpeedsOnlyFamily,
    ReportStudy,
    parameter_study,
    report_study,
)
from .vehicle_study import VehicleParameterStudy, vehicle_parameter_study

__all__ = [
    "LAW_BRAND_A1", "LAW_BRAND_A3", "LAW_BRAND_CLEARANCE", "LAW_BRAND_FLANGE_STIFFNESS",
    "LAW_BRAND_MAX_AMPLITUDE", "FlangeCase", "FlangeStudy", "flange_branch_speeds", "flange_study",
    "law_brand_profile", "FlangeBranchComparison", "compare_flange_branch", "exact_flange_branch",
    "flange_branch_accuracy",
    "REPORT_STUDIES", "ROW_KEYS", "ParameterStudy", "SpeedsOnlyFamily", "ReportStudy", "parameter_study", "report_study",
    "CONCLUSIONS", "ConclusionTable", "report_conclusions",
    "StabilityAssessment", "assess", "params_for_contact",
    "ExactSpeeds", "exact_fold", "exact_speeds",
    "assess_fleet", "FleetProgress", "expand_wheel_paths", "FleetSettings", "assess_profile",
    "fleet_settings", "FleetResult", "read_fleet_results", "WearParameters", "synthetic_fleet",
    "worn_s1002", "ReportReproduction", "reproduce_report",
    "VehicleParameterStudy", "vehicle_parameter_study",
    "BifurcationAnalysis", "bifurcation_analysis", "OrbitAnalysis", "orbit_analysis", "ORBIT_COLUMNS",
]
