// The study report: one self-contained HTML page (no network fetch, no external fonts or scripts,
// readable without JavaScript) with a study's settings, a table of its jobs with their status and
// key numbers, every SVG plot inline and the animation of each cycle found.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace hybridgait {

struct ReportFigure {
  std::string caption;
  std::string svg;  // inline SVG markup (no XML prolog), or empty
};

struct ReportJob {
  std::string name, kind, status, result_status, message;
  std::vector<std::pair<std::string, std::string>> numbers;  // (label, value) shown in the table
  std::vector<std::string> files;                            // in the study's folder, linked
  std::vector<ReportFigure> figures;                         // plots and animations
};

struct Report {
  std::string title;
  std::string description;
  std::string status;  // ok | failed
  std::vector<std::pair<std::string, std::string>> settings;  // (name, value)
  std::vector<ReportJob> jobs;
};

// The page. Each figure's box is a <figure class="plot">; a small inline script (optional: the page
// reads the same without it) records the boxes' positions in <output id="layout"> as JSON
// [[x, y, width, height], ...] in CSS pixels, for checks of the rendered page.
std::string ReportHtml(const Report& report);

}  // namespace hybridgait
