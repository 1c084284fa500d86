#include "karc/bench/report.hpp"

#include "karc/bench/report_chart.hpp"
#include "karc/bench/report_text.hpp"
#include "karc/render/palette.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace karc::bench {

namespace {

using namespace report;

/// What the report needs of one planner on one set of trials (a case, or a robot count of a group).
struct Cell {
  size_t n = 0, solved = 0;
  std::vector<double> runtime, cost, makespan, conflicts, firstSolution;
  std::vector<double> ffCost, ffMakespan, slCost, slMakespan; ///< ratios, solved trials
  std::map<std::string, size_t> statuses;

  void add(const TrialRow &t, const CaseRow &c, const FreeFlow &f) {
    ++statuses[t.status];
    if (t.status == "skipped") // given up (give_up): not run, so not in the success rate
      return;
    ++n;
    if (!std::isnan(t.runtime))
      runtime.push_back(t.runtime);
    if (!std::isnan(t.conflicts))
      conflicts.push_back(t.conflicts);
    if (t.status != "solved")
      return;
    ++solved;
    cost.push_back(t.cost);
    makespan.push_back(t.makespan);
    if (!std::isnan(t.firstSolution))
      firstSolution.push_back(t.firstSolution);
    if (!std::isnan(f.cost) && f.cost > 0) {
      ffCost.push_back(t.cost / f.cost);
      ffMakespan.push_back(t.makespan / f.makespan);
    }
    if (!std::isnan(c.straightCost) && c.straightCost > 0) {
      slCost.push_back(t.cost / c.straightCost);
      slMakespan.push_back(t.makespan / c.straightMakespan);
    }
  }
  std::string failures() const {
    std::string s;
    for (const auto &[k, v] : statuses)
      if (k != "solved")
        s += (s.empty() ? "" : ", ") + std::to_string(v) + " " + (k == "skipped" ? "not run (given up)" : k);
    return s;
  }
};

struct View {
  const Results &r;
  std::vector<std::string> labels;                          ///< planners in experiment order
  std::map<std::string, std::map<std::string, Cell>> cells; ///< case -> planner -> cell
  std::vector<std::string> groups;                          ///< in order of first case
  std::map<std::string, std::vector<const CaseRow *>> groupCases;

  explicit View(const Results &res) : r(res) {
    for (const PlannerRow &p : r.planners)
      labels.push_back(p.label);
    for (const TrialRow &t : r.trials)
      if (t.kind == "plan")
        if (const CaseRow *c = r.findCase(t.caseName))
          cells[c->name][t.planner].add(t, *c, r.freeFlow.at(t.key));
    for (const CaseRow &c : r.cases) {
      if (!c.error.empty() || !cells.count(c.name))
        continue;
      if (!groupCases.count(c.group))
        groups.push_back(c.group);
      groupCases[c.group].push_back(&c);
    }
  }
  std::string color(const std::string &label) const {
    const auto it = std::find(labels.begin(), labels.end(), label);
    return robotColor(static_cast<int>(it - labels.begin()));
  }
  std::string reference() const {
    return std::find(labels.begin(), labels.end(), "karc") != labels.end() ? "karc" : labels.front();
  }
};

std::string legend(const View &v) {
  std::ostringstream o;
  o << "<p class=\"legend\">";
  for (const std::string &l : v.labels)
    o << "<span><i style=\"background:" << v.color(l) << "\"></i>" << escapeXml(l) << "</span>";
  o << "</p>";
  return o.str();
}

std::string groupCharts(const View &v, const std::string &group) {
  std::vector<const CaseRow *> cases = v.groupCases.at(group);
  std::vector<int> xs;
  for (const CaseRow *c : cases)
    xs.push_back(c->robots);
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::vector<Series> success, runtime, cost, conflicts;
  for (const std::string &l : v.labels) {
    Series s{l, v.color(l), {}};
    Series rs = s, cs = s, ks = s;
    for (size_t i = 0; i < xs.size(); ++i) {
      Cell agg;
      for (const CaseRow *c : cases) {
        if (c->robots != xs[i])
          continue;
        auto ci = v.cells.find(c->name);
        if (ci == v.cells.end())
          continue;
        auto pi = ci->second.find(l);
        if (pi == ci->second.end())
          continue;
        const Cell &x = pi->second;
        agg.n += x.n;
        agg.solved += x.solved;
        agg.runtime.insert(agg.runtime.end(), x.runtime.begin(), x.runtime.end());
        agg.cost.insert(agg.cost.end(), x.cost.begin(), x.cost.end());
        agg.conflicts.insert(agg.conflicts.end(), x.conflicts.begin(), x.conflicts.end());
      }
      if (agg.n == 0)
        continue;
      const std::string at = l + ", " + std::to_string(xs[i]) + " robots: ";
      const std::string solved = std::to_string(agg.solved) + "/" + std::to_string(agg.n) + " solved";
      s.points.push_back(
          {i, 100.0 * static_cast<double>(agg.solved) / static_cast<double>(agg.n), kNone, kNone, at + solved});
      rs.points.push_back({i, median(agg.runtime), lo(agg.runtime), hi(agg.runtime),
                           at + "runtime median " + sig(median(agg.runtime)) + " s [" + sig(lo(agg.runtime)) + ", " +
                               sig(hi(agg.runtime)) + "], " + solved});
      cs.points.push_back({i, median(agg.cost), lo(agg.cost), hi(agg.cost),
                           at + "cost median " + sig(median(agg.cost)) + " s [" + sig(lo(agg.cost)) + ", " +
                               sig(hi(agg.cost)) + "], " + solved});
      ks.points.push_back({i, median(agg.conflicts), lo(agg.conflicts), hi(agg.conflicts),
                           at + "conflicts median " + sig(median(agg.conflicts)) + " [" + sig(lo(agg.conflicts)) +
                               ", " + sig(hi(agg.conflicts)) + "]"});
    }
    success.push_back(s);
    runtime.push_back(rs);
    cost.push_back(cs);
    conflicts.push_back(ks);
  }
  std::ostringstream o;
  o << "<div class=\"charts\">" << chart("success rate", "% solved", xs, success, false, 100.0)
    << chart("runtime (median, min-max)", "seconds (log)", xs, runtime, true)
    << chart("cost of solved runs", "sum of durations (s)", xs, cost, false)
    << chart("conflicts found", "conflicts", xs, conflicts, false) << "</div>";
  return o.str();
}

std::string avgStd(const std::vector<double> &v) { return v.empty() ? "-" : sig(mean(v)) + " / " + sig(stddev(v)); }

std::string caseTable(const View &v) {
  std::ostringstream o;
  o << "<table class=\"t1\"><thead><tr><th>case</th><th>robots</th><th>planner</th><th>success</th>"
       "<th>runtime s<br>avg / std</th><th>cost s<br>avg / std</th><th>makespan s<br>avg / std</th>"
       "<th>conflicts<br>avg / std</th><th>cost / free flow<br>median</th><th>makespan / free flow<br>median</th>"
       "<th>cost / straight line<br>median</th><th>makespan / straight line<br>median</th><th>not solved</th>"
       "</tr></thead><tbody>";
  for (const std::string &g : v.groups)
    for (const CaseRow *c : v.groupCases.at(g))
      for (const std::string &l : v.labels) {
        auto ci = v.cells.at(c->name).find(l);
        if (ci == v.cells.at(c->name).end())
          continue;
        const Cell &x = ci->second;
        o << "<tr><td title=\"" << escapeXml(c->origin) << "\">" << escapeXml(c->name) << "</td><td>" << c->robots
          << "</td><td><i class=\"sw\" style=\"background:" << v.color(l) << "\"></i>" << escapeXml(l) << "</td><td>"
          << (x.n ? std::to_string(x.solved) + "/" + std::to_string(x.n) : "-") << "</td><td>" << avgStd(x.runtime)
          << "</td><td>" << avgStd(x.cost) << "</td><td>" << avgStd(x.makespan) << "</td><td>" << avgStd(x.conflicts)
          << "</td><td>" << fix(median(x.ffCost)) << "</td><td>" << fix(median(x.ffMakespan)) << "</td><td>"
          << fix(median(x.slCost)) << "</td><td>" << fix(median(x.slMakespan)) << "</td><td>" << escapeXml(x.failures())
          << "</td></tr>";
      }
  o << "</tbody></table>";
  return o.str();
}

std::string ratioTable(const View &v) {
  const std::string ref = v.reference();
  std::vector<std::string> others;
  for (const std::string &l : v.labels)
    if (l != ref)
      others.push_back(l);
  if (others.empty())
    return "";
  std::ostringstream o;
  o << "<p>Ratios of medians, each planner against <b>" << escapeXml(ref)
    << "</b> on the same case (same run, same seeds): runtime over all trials, cost over solved trials; "
       "above 1 means slower or costlier than "
    << escapeXml(ref) << ".</p><table class=\"ratios\"><thead><tr><th>case</th>";
  for (const std::string &l : others)
    o << "<th>" << escapeXml(l) << "<br>runtime</th><th>" << escapeXml(l) << "<br>cost</th>";
  o << "</tr></thead><tbody>";
  std::map<std::string, std::vector<double>> allRt, allCost;
  for (const std::string &g : v.groups)
    for (const CaseRow *c : v.groupCases.at(g)) {
      const auto &cc = v.cells.at(c->name);
      if (!cc.count(ref))
        continue;
      const Cell &r = cc.at(ref);
      o << "<tr><td>" << escapeXml(c->name) << "</td>";
      for (const std::string &l : others) {
        double rt = kNone, co = kNone;
        if (cc.count(l)) {
          const Cell &x = cc.at(l);
          rt = median(x.runtime) / median(r.runtime);
          co = median(x.cost) / median(r.cost);
        }
        if (!std::isnan(rt))
          allRt[l].push_back(rt);
        if (!std::isnan(co))
          allCost[l].push_back(co);
        o << "<td>" << fix(rt) << "</td><td>" << fix(co) << "</td>";
      }
      o << "</tr>";
    }
  o << "<tr class=\"sum\"><td>median over cases</td>";
  for (const std::string &l : others)
    o << "<td>" << fix(median(allRt[l])) << "</td><td>" << fix(median(allCost[l])) << "</td>";
  o << "</tr></tbody></table>";
  return o.str();
}

std::string plannerSummary(const View &v) {
  std::ostringstream o;
  o << "<table class=\"summary\"><thead><tr><th>planner</th><th>cases</th><th>trials</th><th>success rate p</th>"
       "<th>median runtime s</th><th>median time to first solution s</th><th>median cost s</th>"
       "<th>median cost / free flow</th><th>not solved</th></tr></thead><tbody>";
  for (const std::string &l : v.labels) {
    Cell all;
    size_t cases = 0;
    for (const auto &[name, byPlanner] : v.cells) {
      auto it = byPlanner.find(l);
      if (it == byPlanner.end())
        continue;
      const Cell &x = it->second;
      for (const auto &[k, n] : x.statuses)
        all.statuses[k] += n;
      if (x.n == 0) // given up on that case: none of its trials ran
        continue;
      ++cases;
      all.n += x.n;
      all.solved += x.solved;
      all.runtime.insert(all.runtime.end(), x.runtime.begin(), x.runtime.end());
      all.firstSolution.insert(all.firstSolution.end(), x.firstSolution.begin(), x.firstSolution.end());
      all.cost.insert(all.cost.end(), x.cost.begin(), x.cost.end());
      all.ffCost.insert(all.ffCost.end(), x.ffCost.begin(), x.ffCost.end());
    }
    if (all.n == 0)
      continue;
    o << "<tr><td><i class=\"sw\" style=\"background:" << v.color(l) << "\"></i>" << escapeXml(l) << "</td><td>"
      << cases << "</td><td>" << all.n << "</td><td>"
      << fix(static_cast<double>(all.solved) / static_cast<double>(all.n)) << "</td><td>" << sig(median(all.runtime))
      << "</td><td>" << sig(median(all.firstSolution)) << "</td><td>" << sig(median(all.cost)) << "</td><td>"
      << fix(median(all.ffCost)) << "</td><td>" << escapeXml(all.failures()) << "</td></tr>";
  }
  o << "</tbody></table>";
  return o.str();
}

std::string header(const Results &r) {
  std::ostringstream o;
  size_t plans = 0;
  for (const TrialRow &t : r.trials)
    plans += t.kind == "plan";
  o << "<p>" << r.trials.size() << " of " << r.expectedTrials << " trials recorded (" << plans
    << " planner runs, the rest robots planned alone for the free-flow reference); limit " << sig(r.timeLimit)
    << " s and " << sig(r.memoryLimit) << " MiB per trial. Database: <code>" << escapeXml(r.path) << "</code>.</p>";
  o << "<table class=\"runs\"><thead><tr><th>run</th><th>host</th><th>CPU</th><th>cores</th><th>memory</th>"
       "<th>OS</th><th>karc</th><th>shard</th><th>jobs x threads</th><th>started</th><th>finished</th>"
       "<th>load average<br>start / end</th></tr>"
       "</thead><tbody>";
  for (const RunRow &u : r.runs)
    o << "<tr><td>" << u.id << "</td><td>" << escapeXml(u.host) << "</td><td>" << escapeXml(u.cpu) << "</td><td>"
      << u.cores << "</td><td>" << fix(u.memoryMiB / 1024.0, 1) << " GiB</td><td>" << escapeXml(u.os) << "</td><td>"
      << escapeXml(u.karcVersion) << "</td><td>" << escapeXml(u.shard) << "</td><td>" << u.jobs << " x " << u.threads
      << "</td><td>" << escapeXml(u.started) << "</td><td>"
      << escapeXml(u.finished.empty() ? "(did not finish)" : u.finished) << "</td><td>" << fix(u.loadStart) << " / "
      << fix(u.loadEnd) << "</td></tr>";
  o << "</tbody></table>";
  std::vector<const CaseRow *> skipped;
  for (const CaseRow &c : r.cases)
    if (!c.error.empty())
      skipped.push_back(&c);
  if (!skipped.empty()) {
    o << "<details><summary>" << skipped.size()
      << " cases skipped: karc cannot load them</summary><ul class=\"skipped\">";
    for (const CaseRow *c : skipped)
      o << "<li>" << escapeXml(c->name) << ": " << escapeXml(c->error) << "</li>";
    o << "</ul></details>";
  }
  return o.str();
}

constexpr const char *kStyle = R"css(
body{font:14px/1.4 system-ui,sans-serif;margin:24px;color:#222;max-width:1500px}
h1{font-size:22px}h2{font-size:18px;margin-top:32px;border-bottom:1px solid #ccc}h3{font-size:15px;margin:18px 0 4px}
table{border-collapse:collapse;margin:8px 0;font-size:12.5px}th,td{border:1px solid #ddd;padding:3px 6px;text-align:right}
th{background:#f4f4f4;text-align:center}td:first-child{text-align:left}tr.sum td{font-weight:bold}
.charts{display:flex;flex-wrap:wrap;gap:8px}.chart{background:#fff;border:1px solid #eee}
.ct{font-size:13px;font-weight:600}.tk{font-size:10.5px;fill:#555}.al{font-size:11px;fill:#333}.na{fill:#999}
.pa{fill:none;stroke:#bbb}.gr{stroke:#eee}.legend span{margin-right:14px;white-space:nowrap}
.legend i,.sw{display:inline-block;width:11px;height:11px;margin-right:4px;vertical-align:-1px}
code{font-size:12px}pre{background:#f7f7f7;padding:8px;font-size:12px;overflow:auto;max-height:320px}
)css";

} // namespace

std::string renderReport(const std::vector<Results> &results) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>karc benchmark report</title><style>"
    << kStyle << "</style></head><body>\n<h1>karc benchmark report</h1>\n";
  o << "<p>Every answer counted as solved was accepted by karc's exact checker. Runtime: the planner's wall time, "
       "median and min-max over all trials (unsolved ones at the time they stopped); cost (sum of the robots' "
       "trajectory durations) and makespan over solved trials. Free flow: each robot planned alone with the same "
       "planner, options and seed; straight line: distance / top speed of each robot.</p>\n";
  for (const Results &r : results) {
    const View v(r);
    o << "<section class=\"experiment\"><h2>" << escapeXml(r.name) << "</h2>\n" << header(r);
    if (v.labels.empty() || v.groups.empty()) {
      o << "<p>No planner runs recorded yet.</p></section>\n";
      continue;
    }
    o << "<h3>Planners over all cases</h3>" << plannerSummary(v) << legend(v);
    for (const std::string &g : v.groups)
      o << "<h3>" << escapeXml(g) << "</h3>\n" << groupCharts(v, g) << "\n";
    o << "<h3>Per case (avg / std over trials, as the paper's Table I)</h3>\n" << caseTable(v) << "\n";
    o << "<h3>Ratios of medians</h3>\n" << ratioTable(v) << "\n";
    o << "<details><summary>Experiment file</summary><pre>" << escapeXml(r.experiment)
      << "</pre></details></section>\n";
  }
  o << "</body></html>\n";
  return o.str();
}

} // namespace karc::bench
