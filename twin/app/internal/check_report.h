// The files of `twin check --out DIR` (check_files.md): report.json, clearance.csv and report.html.
#pragma once

#include <string>

#include "twin/app/internal/check_run.h"

namespace twin::app {

std::string checkReportJson(const CheckRun& run);
std::string checkClearanceCsv(const CheckRun& run);
// One self-contained page: summary and verdict, clearance timelines (inline SVG, margin drawn),
// the event table, the cell at the worst moment (an SVG projection of the posed scene). The scene
// of `run` must be posed at run.time_of_min_s (runCheck leaves it there).
std::string checkReportHtml(const CheckRun& run);

// Pair label "a|b" of the CSV header and the HTML.
std::string pairLabel(const CheckRun& run, int pair);
// "link-environment", "rope-link", ... (kinds sorted) for the timeline groups.
std::string pairGroup(const CheckRun& run, int pair);

}  // namespace twin::app
