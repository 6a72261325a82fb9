#include "rearrange/render/evidence_index.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <vector>

#include "rearrange/common/file_io.h"

namespace rearrange::render {
namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string number(const Json& v, int digits = 2) {
  if (!v.is_number()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v.get<double>());
  return buf;
}

std::string yesNo(const Json& v) { return v.is_boolean() ? (v.get<bool>() ? "yes" : "no") : "-"; }
std::string text(const Json& v) { return v.is_null() ? "-" : v.is_string() ? v.get<std::string>() : v.dump(); }

const Json& field(const Json& j, const char* key) {
  static const Json null;
  return j.is_object() && j.contains(key) ? j.at(key) : null;
}

std::string verdict(const char* what, const Json& success) {
  if (!success.is_boolean()) return "";
  const bool ok = success.get<bool>();
  return std::string("<p class=\"") + (ok ? "ok" : "bad") + "\">" + what + ": " + (ok ? "SUCCESS" : "FAILURE") + "</p>\n";
}

std::string table(const std::vector<std::string>& head, const std::vector<std::vector<std::string>>& rows) {
  std::string h = "<table>\n<tr>";
  for (const auto& c : head) h += "<th>" + escape(c) + "</th>";
  h += "</tr>\n";
  for (const auto& r : rows) {
    h += "<tr>";
    for (const auto& c : r) h += "<td>" + escape(c) + "</td>";
    h += "</tr>\n";
  }
  return h + "</table>\n";
}

}  // namespace

std::string evidenceIndexHtml(const std::string& directory, const Json& report) {
  namespace fs = std::filesystem;
  const auto exists = [&](const std::string& name) { return fs::is_regular_file(fs::path(directory) / name); };
  std::vector<std::string> steps;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(directory, ec)) {
    const std::string n = e.path().filename().string();
    if (e.is_regular_file() && n.size() > 4 && n.substr(n.size() - 4) == ".png" &&
        (n.rfind("place_", 0) == 0 || n.rfind("op_", 0) == 0))
      steps.push_back(n);
  }
  std::sort(steps.begin(), steps.end());
  const Json& check = field(report, "image_check");
  const bool lattice = report.contains("cells");

  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>rearrange evidence</title>\n"
      "<style>body{font:15px/1.4 sans-serif;margin:20px;color:#222}table{border-collapse:collapse;margin:8px 0}"
      "td,th{padding:2px 8px;border-bottom:1px solid #ddd;text-align:right}.ok{color:#176f2c;font-weight:bold}"
      ".bad{color:#b3261e;font-weight:bold}img{max-width:100%;border:1px solid #ccc}"
      ".steps img{width:32%;margin:2px}</style>\n</head>\n<body>\n";
  h += std::string("<h1>") + (lattice ? "Lattice" : "Tabletop") + " rollout evidence</h1>\n";
  h += verdict("physics", field(report, "success"));
  h += verdict("pixels", field(check, "success"));
  if (exists("replay.html")) h += "<p><a id=\"replay\" href=\"replay.html\">interactive 3D replay</a></p>\n";
  if (lattice) {
    h += "<p>tolerance " + number(field(report, "tolerance_mm"), 1) + " mm, " + text(field(report, "correct_cells")) +
         " cells correct, max position error " + number(field(report, "max_position_error_mm")) + " mm (physics), " +
         number(field(check, "max_position_error_mm")) + " mm (pixels)</p>\n";
    std::map<int, Json> seen;
    for (const Json& c : field(check, "cells")) seen[c.value("cell", 0)] = c;
    std::vector<std::vector<std::string>> rows;
    for (const Json& c : field(report, "cells")) {
      const Json& p = seen[c.value("cell", 0)];
      rows.push_back({text(field(c, "cell")), text(field(c, "expected")), text(field(c, "found")),
                      number(field(c, "position_error_mm")), text(field(p, "found")), number(field(p, "position_error_mm")),
                      yesNo(field(c, "correct"))});
    }
    h += table({"cell", "expected", "found (physics)", "error, physics [mm]", "found (pixels)", "error, pixels [mm]", "correct"}, rows);
  } else {
    h += "<p>tolerance " + number(field(report, "tolerance_mm"), 1) + " mm, max goal error " +
         number(field(report, "max_goal_error_mm")) + " mm (physics), " + number(field(check, "max_goal_error_mm")) +
         " mm (pixels)</p>\n";
    std::map<int, Json> seen;
    for (const Json& o : field(check, "objects")) seen[o.value("id", 0)] = o;
    std::vector<std::vector<std::string>> rows;
    for (const Json& o : field(report, "objects")) {
      const Json& p = seen[o.value("id", 0)];
      rows.push_back({text(field(o, "id")), number(field(o, "goal_error_mm")),
                      field(p, "seen").is_boolean() && !p.at("seen").get<bool>() ? "not seen" : number(field(p, "goal_error_mm")),
                      yesNo(field(o, "disturbed")), text(field(o, "corrections"))});
    }
    h += table({"object", "goal error, physics [mm]", "goal error, pixels [mm]", "disturbed", "corrections"}, rows);
  }
  if (exists("summary.png")) h += "<h2>Summary</h2>\n<p><img src=\"summary.png\" alt=\"start, goal and final\"></p>\n";
  std::string frames;
  for (const char* n : {"start.png", "goal.png", "final.png"})
    if (exists(n)) frames += std::string("<a href=\"") + n + "\"><img src=\"" + n + "\" alt=\"" + n + "\"></a>\n";
  if (!frames.empty()) h += "<h2>Start, goal, final</h2>\n<div class=\"steps\">\n" + frames + "</div>\n";
  if (!steps.empty()) {
    h += std::string("<h2>") + (lattice ? "After each operation" : "After each action") + "</h2>\n<div class=\"steps\">\n";
    for (const auto& n : steps) h += "<a href=\"" + escape(n) + "\"><img src=\"" + escape(n) + "\" alt=\"" + escape(n) + "\"></a>\n";
    h += "</div>\n";
  }
  std::string anim;
  for (const char* n : {"animation.gif", "animation.mp4"})
    if (exists(n)) anim += std::string("<li><a href=\"") + n + "\">" + n + "</a></li>\n";
  if (!anim.empty()) h += "<h2>Animation</h2>\n<ul>\n" + anim + "</ul>\n";
  return h + "</body>\n</html>\n";
}

std::string writeEvidenceIndex(const std::string& directory, const Json& report) {
  const std::string path = (std::filesystem::path(directory) / "index.html").string();
  OutputFile out(path);
  out.write(evidenceIndexHtml(directory, report));
  out.commit();
  return path;
}

}  // namespace rearrange::render
