"""Analysis of runs: the linear analysis of eq 5 (:mod:`.linear`), measures of sampled signals (:mod:`.signal`)
and the measures of a run, its impacts, summary and regime (:mod:`.measures`)."""

from .linear import NaturalFrequencies, natural_frequencies
from .measures import (
    REGIMES,
    Impacts,
    Sections,
    Summary,
    Trend,
    classify,
    contact_impulses,
    failed_summary,
    impacts,
    read_sections,
    section_period,
    section_trend,
    settled,
    summarize,
)
from .signal import (
    detect_period,
    fft_frequency,
    local_maxima,
    settling_index,
    upward_crossings,
    values_at_upward_crossings,
)

__all__ = [
    "REGIMES",
    "Impacts",
    "NaturalFrequencies",
    "Sections",
    "Summary",
    "Trend",
    "classify",
    "contact_impulses",
    "detect_period",
    "failed_summary",
    "fft_frequency",
    "impacts",
    "local_maxima",
    "natural_frequencies",
    "read_sections",
    "section_period",
    "section_trend",
    "settled",
    "settling_index",
    "summarize",
    "upward_crossings",
    "values_at_upward_crossings",
]
