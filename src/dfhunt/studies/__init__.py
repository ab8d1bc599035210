"""Case studies and workflows, one layer above the wheelset model.

:mod:`dfhunt.wheelset` is the model — parameters, profiles, describing functions,
limit cycles, exact orbits — and stays a library: it never imports from here.  This
layer composes its public functions into the questions a study asks, with the
study's own assumptions documented where they are made:

* :mod:`.law_brand` — the Law & Brand flange-contact study (report Appendix B):
  cubic profiles with and without the flange, contact and climb speeds;
* :mod:`.law_brand_orbits` — the same study against exact periodic orbits.

Parameter studies (sweeps over parameter sets), stability assessments and fleet
runners (many vehicles, many profiles, persisted results) belong here too.
"""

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
from .law_brand_orbits import (
    FlangeBranchComparison,
    compare_flange_branch,
    exact_flange_branch,
    flange_branch_accuracy,
)

__all__ = [
    "LAW_BRAND_A1", "LAW_BRAND_A3", "LAW_BRAND_CLEARANCE", "LAW_BRAND_FLANGE_STIFFNESS",
    "LAW_BRAND_MAX_AMPLITUDE", "FlangeCase", "FlangeStudy", "flange_branch_speeds", "flange_study",
    "law_brand_profile", "FlangeBranchComparison", "compare_flange_branch", "exact_flange_branch",
    "flange_branch_accuracy",
]
