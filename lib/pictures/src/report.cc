#include "hybridgait/pictures/report.h"

#include <sstream>

#include "hybridgait/pictures/plot.h"

namespace hybridgait {

namespace {

using plot::XmlEscape;

std::string HtmlEscape(const std::string& text) { return XmlEscape(text); }

constexpr const char* kStyle =
    "body{font-family:sans-serif;max-width:60em;margin:1.5em auto;padding:0 1em;color:#222;"
    "line-height:1.4}"
    "table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #bbb;padding:.25em .6em;"
    "text-align:left;vertical-align:top}th{background:#eee}"
    ".ok{color:#060}.failed,.skipped{color:#a00;font-weight:bold}"
    "figure.plot{display:inline-block;margin:.5em 1em .5em 0;vertical-align:top}"
    "figure.plot svg{max-width:100%;height:auto;border:1px solid #ddd}"
    "figcaption{font-size:.9em;color:#444}dl{display:grid;grid-template-columns:max-content auto;"
    "gap:.1em 1em}dt{font-weight:bold}dd{margin:0}output{display:none}";

// Records the figure boxes for checks of the rendered page; the page does not need it.
constexpr const char* kLayoutScript =
    "(function(){var r=[];document.querySelectorAll('figure.plot').forEach(function(f){"
    "var b=f.getBoundingClientRect();r.push([b.left+window.scrollX,b.top+window.scrollY,b.width,"
    "b.height]);});document.getElementById('layout').textContent=JSON.stringify(r);})();";

}  // namespace

std::string ReportHtml(const Report& report) {
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
      << "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
         "script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:\">\n"
      << "<meta name=\"viewport\" content=\"width=device-width\">\n"
      << "<title>" << HtmlEscape(report.title) << "</title>\n<style>" << kStyle
      << "</style></head><body>\n<h1>" << HtmlEscape(report.title) << "</h1>\n";
  if (!report.description.empty()) out << "<p>" << HtmlEscape(report.description) << "</p>\n";
  out << "<p>Status: <span class=\"" << HtmlEscape(report.status) << "\">"
      << HtmlEscape(report.status) << "</span></p>\n<h2>Settings</h2>\n<dl>\n";
  for (const auto& [name, value] : report.settings) {
    out << "<dt>" << HtmlEscape(name) << "</dt><dd>" << HtmlEscape(value) << "</dd>\n";
  }
  out << "</dl>\n<h2>Jobs</h2>\n<table>\n<tr><th>job</th><th>kind</th><th>status</th>"
         "<th>result</th><th>key numbers</th><th>files</th></tr>\n";
  for (const ReportJob& job : report.jobs) {
    out << "<tr><td><a href=\"#job-" << HtmlEscape(job.name) << "\">" << HtmlEscape(job.name)
        << "</a></td><td>" << HtmlEscape(job.kind) << "</td><td class=\"" << HtmlEscape(job.status)
        << "\">" << HtmlEscape(job.status) << "</td><td>" << HtmlEscape(job.result_status)
        << "</td><td>";
    for (size_t i = 0; i < job.numbers.size(); ++i) {
      out << (i ? "<br>" : "") << HtmlEscape(job.numbers[i].first) << " "
          << HtmlEscape(job.numbers[i].second);
    }
    out << "</td><td>";
    for (size_t i = 0; i < job.files.size(); ++i) {
      out << (i ? ", " : "") << "<a href=\"" << HtmlEscape(job.files[i]) << "\">"
          << HtmlEscape(job.files[i]) << "</a>";
    }
    out << "</td></tr>\n";
  }
  out << "</table>\n";
  for (const ReportJob& job : report.jobs) {
    out << "<h2 id=\"job-" << HtmlEscape(job.name) << "\">" << HtmlEscape(job.name) << " ("
        << HtmlEscape(job.kind) << ")</h2>\n";
    if (!job.message.empty()) out << "<p>" << HtmlEscape(job.message) << "</p>\n";
    for (const ReportFigure& f : job.figures) {
      if (f.svg.empty()) continue;
      out << "<figure class=\"plot\">" << f.svg << "<figcaption>" << HtmlEscape(f.caption)
          << "</figcaption></figure>\n";
    }
  }
  out << "<output id=\"layout\"></output>\n<script>" << kLayoutScript
      << "</script>\n</body></html>\n";
  return out.str();
}

}  // namespace hybridgait
