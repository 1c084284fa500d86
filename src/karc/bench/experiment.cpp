#include "karc/bench/experiment.hpp"

#include "karc/io/error.hpp"
#include "karc/io/yaml_util.hpp"
#include "karc/planner/free_flow.hpp"
#include "karc/planner/planner.hpp"
#include "karc/scenario/scenarios.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

namespace karc::bench {

namespace fs = std::filesystem;

namespace {

/// FNV-1a, 64 bit: a digest that is the same on every machine (std::hash is not).
std::string digest(const std::string &s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

/// Names become file names and keys: letters, digits, '-', '_' and '.' only.
std::string sanitize(const std::string &s) {
  std::string out;
  for (char c : s)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  return out;
}

void fillStraightLine(Case &c) {
  c.robots = static_cast<int>(c.instance.robots.size());
  const FreeFlowTotals t = straightLineTotals(c.instance);
  c.straightCost = t.cost;
  c.straightMakespan = t.makespan;
  std::set<std::string> models;
  for (const RobotSpec &r : c.instance.robots)
    models.insert(r.model->name());
  c.model = models.size() == 1 ? *models.begin() : "mixed";
}

struct Parser {
  const std::string &file;
  const std::string &baseDir;
  yaml::Ctx c{file};

  int integer(const YAML::Node &n, const std::string &field, int lo, int hi) const {
    const double v = c.number(n, field);
    if (v != std::floor(v) || v < lo || v > hi)
      c.fail(n, field, "expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi));
    return static_cast<int>(v);
  }

  std::vector<int> integers(const YAML::Node &n, const std::string &field, int lo, int hi) const {
    std::vector<int> out;
    if (n.IsSequence()) {
      if (n.size() == 0)
        c.fail(n, field, "empty list");
      for (size_t i = 0; i < n.size(); ++i)
        out.push_back(integer(n[i], field + "[" + std::to_string(i) + "]", lo, hi));
    } else
      out.push_back(integer(n, field, lo, hi));
    return out;
  }

  std::vector<std::string> strings(const YAML::Node &n, const std::string &field) const {
    std::vector<std::string> out;
    if (n.IsSequence()) {
      if (n.size() == 0)
        c.fail(n, field, "empty list");
      for (size_t i = 0; i < n.size(); ++i)
        out.push_back(c.string(n[i], field + "[" + std::to_string(i) + "]"));
    } else
      out.push_back(c.string(n, field));
    return out;
  }

  void onlyKeys(const YAML::Node &map, const std::string &field, std::initializer_list<const char *> keys) const {
    if (!map.IsMap())
      c.fail(map, field, "expected a map");
    for (const auto &kv : map) {
      const std::string k = kv.first.Scalar();
      if (std::none_of(keys.begin(), keys.end(), [&](const char *x) { return k == x; })) {
        std::string known;
        for (const char *x : keys)
          known += (known.empty() ? "" : ", ") + std::string(x);
        c.fail(kv.first, (field.empty() ? "" : field + ".") + k, "unknown key (known: " + known + ")");
      }
    }
  }

  void scenarioCases(const YAML::Node &n, const std::string &f, std::vector<Case> &out) const {
    onlyKeys(n, f, {"scenario", "robots", "models"});
    const std::string scen = c.string(c.require(n, "scenario", f + ".scenario"), f + ".scenario");
    const std::vector<int> counts =
        integers(c.require(n, "robots", f + ".robots"), f + ".robots", 1, kMaxScenarioRobots);
    std::vector<std::string> models = {""};
    if (n["models"])
      models = strings(n["models"], f + ".models");
    for (const std::string &m : models)
      for (int k : counts) {
        Case cs;
        try {
          cs.instance = makeScenario(scen, k, m);
        } catch (const InputError &e) {
          c.fail(n, f, e.what());
        }
        fillStraightLine(cs);
        cs.scenario = scen;
        cs.name = sanitize(scen + "-" + std::to_string(k) + "-" + cs.model);
        cs.group = scen + " / " + cs.model;
        cs.generated = true;
        cs.origin = "karc scenario " + scen + " --robots " + std::to_string(k) + (m.empty() ? "" : " --model " + m);
        out.push_back(std::move(cs));
      }
  }

  void instanceCases(const YAML::Node &n, const std::string &f, std::vector<Case> &out) const {
    onlyKeys(n, f, {"instances"});
    const YAML::Node pn = n["instances"];
    const std::string given = c.string(pn, f + ".instances");
    fs::path p(given);
    if (p.is_relative())
      p = fs::path(baseDir) / p;
    std::error_code ec;
    std::vector<fs::path> files;
    std::string scenario;
    if (fs::is_directory(p, ec)) {
      for (const auto &e : fs::directory_iterator(p, ec))
        if (e.is_regular_file() && (e.path().extension() == ".yaml" || e.path().extension() == ".yml"))
          files.push_back(e.path());
      std::sort(files.begin(), files.end());
      fs::path q = p.lexically_normal();
      if (q.filename().empty())
        q = q.parent_path();
      scenario = q.filename().string();
      if (files.empty())
        c.fail(pn, f + ".instances", "no .yaml files in folder '" + given + "'");
    } else if (fs::is_regular_file(p, ec)) {
      files.push_back(p);
      scenario = p.stem().string();
    } else
      c.fail(pn, f + ".instances", "no such file or folder '" + given + "'");
    for (const fs::path &file : files) {
      Case cs;
      cs.scenario = scenario;
      cs.name = sanitize(file.stem().string());
      cs.origin = file.lexically_normal().string();
      try {
        cs.instance = loadInstance(file.string());
        fillStraightLine(cs);
      } catch (const InputError &e) {
        cs.error = e.what();
        cs.model = "?";
      }
      cs.group = scenario + " / " + cs.model;
      out.push_back(std::move(cs));
    }
  }
};

} // namespace

const char *kindName(TrialKind k) { return k == TrialKind::Plan ? "plan" : "free_flow"; }

Experiment parseExperiment(const std::string &text, const std::string &file, const std::string &baseDir,
                           const OptionCheck &checkOption) {
  const YAML::Node root = yaml::parse(text, file);
  Parser p{file, baseDir};
  const yaml::Ctx &c = p.c;
  if (!root.IsMap())
    inputError(file, 0, "", "expected a map with cases, planners, seeds and time_limit");
  p.onlyKeys(root, "",
             {"name", "description", "time_limit", "grace", "memory_limit", "threads", "free_flow", "give_up", "seeds",
              "cases", "planners"});
  Experiment ex;
  ex.file = file;
  ex.name = root["name"] ? c.string(root["name"], "name") : fs::path(file).stem().string();
  if (root["description"])
    ex.description = c.string(root["description"], "description");
  ex.timeLimit = c.number(c.require(root, "time_limit", "time_limit"), "time_limit");
  if (ex.timeLimit <= 0 || ex.timeLimit > 1e6)
    c.fail(root["time_limit"], "time_limit", "must be in (0, 1e6] seconds");
  if (root["grace"]) {
    ex.grace = c.number(root["grace"], "grace");
    if (ex.grace < 0 || ex.grace > 3600)
      c.fail(root["grace"], "grace", "must be in [0, 3600] seconds");
  }
  ex.memoryLimit = 4096;
  if (root["memory_limit"]) {
    ex.memoryLimit = c.number(root["memory_limit"], "memory_limit");
    if (ex.memoryLimit < 16 || ex.memoryLimit > 1 << 24)
      c.fail(root["memory_limit"], "memory_limit", "must be in [16, 16777216] MiB");
  }
  if (root["threads"])
    ex.threads = p.integer(root["threads"], "threads", 0, 1024);
  if (root["free_flow"])
    ex.freeFlow = c.boolean(root["free_flow"], "free_flow");

  const YAML::Node seeds = c.require(root, "seeds", "seeds");
  if (seeds.IsSequence()) {
    for (int s : p.integers(seeds, "seeds", 0, 1 << 30))
      ex.seeds.push_back(static_cast<unsigned>(s));
    std::set<unsigned> uniq(ex.seeds.begin(), ex.seeds.end());
    if (uniq.size() != ex.seeds.size())
      c.fail(seeds, "seeds", "a seed is listed twice");
  } else
    for (int s = 1, n = p.integer(seeds, "seeds", 1, 100000); s <= n; ++s)
      ex.seeds.push_back(static_cast<unsigned>(s));
  if (root["give_up"])
    ex.giveUp = p.integer(root["give_up"], "give_up", 0, static_cast<int>(ex.seeds.size()));

  const YAML::Node cases = c.require(root, "cases", "cases");
  if (!cases.IsSequence() || cases.size() == 0)
    c.fail(cases, "cases", "expected a non-empty list");
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string f = "cases[" + std::to_string(i) + "]";
    if (cases[i].IsMap() && cases[i]["scenario"])
      p.scenarioCases(cases[i], f, ex.cases);
    else if (cases[i].IsMap() && cases[i]["instances"])
      p.instanceCases(cases[i], f, ex.cases);
    else
      c.fail(cases[i], f, "expected a map with 'scenario' (and 'robots') or 'instances'");
    std::set<std::string> seen;
    for (size_t k = 0; k < ex.cases.size(); ++k)
      if (!seen.insert(ex.cases[k].name).second)
        c.fail(cases[i], f, "two cases named '" + ex.cases[k].name + "'");
  }

  const YAML::Node planners = c.require(root, "planners", "planners");
  if (!planners.IsSequence() || planners.size() == 0)
    c.fail(planners, "planners", "expected a non-empty list");
  const std::vector<std::string> known = plannerNames();
  std::set<std::string> labels;
  for (size_t i = 0; i < planners.size(); ++i) {
    const std::string f = "planners[" + std::to_string(i) + "]";
    const YAML::Node n = planners[i];
    p.onlyKeys(n, f, {"planner", "label", "options"});
    PlannerConfig pc;
    const YAML::Node pn = c.require(n, "planner", f + ".planner");
    pc.planner = c.string(pn, f + ".planner");
    if (std::find(known.begin(), known.end(), pc.planner) == known.end()) {
      std::string names;
      for (const auto &k : known)
        names += (names.empty() ? "" : ", ") + k;
      c.fail(pn, f + ".planner", "unknown planner '" + pc.planner + "' (known: " + names + ")");
    }
    pc.label = n["label"] ? c.string(n["label"], f + ".label") : pc.planner;
    if (pc.label.empty() || sanitize(pc.label) != pc.label)
      c.fail(n["label"] ? n["label"] : pn, f + ".label", "use letters, digits, '-', '_' and '.' only");
    if (!labels.insert(pc.label).second)
      c.fail(n["label"] ? n["label"] : pn, f + ".label",
             "two planners labelled '" + pc.label + "' (give each configuration its own label)");
    if (const YAML::Node o = n["options"]) {
      if (!o.IsMap())
        c.fail(o, f + ".options", "expected a map of `karc plan` options to values");
      for (const auto &kv : o) {
        const std::string k = kv.first.Scalar();
        static const std::set<std::string> owned = {"planner", "seed", "time-limit", "threads", "output",
                                                    "stats",   "o",    "verbose",    "v"};
        if (owned.count(k))
          c.fail(kv.first, f + ".options." + k, "set by the harness (see docs/bench.md)");
        if (!kv.second.IsScalar())
          c.fail(kv.second, f + ".options." + k,
                 "expected one value (a number, word or true/false), not a list or map");
        const std::string v = kv.second.Scalar();
        if (const std::string why = checkOption(k, v); !why.empty())
          c.fail(kv.first, f + ".options." + k, why);
        pc.options[k] = v;
      }
    }
    ex.planners.push_back(std::move(pc));
  }

  nlohmann::json fp;
  fp["time_limit"] = ex.timeLimit;
  fp["grace"] = ex.grace;
  fp["memory_limit"] = ex.memoryLimit;
  fp["free_flow"] = ex.freeFlow;
  fp["seeds"] = ex.seeds;
  if (ex.giveUp > 0)
    fp["give_up"] = ex.giveUp;
  for (const Case &cs : ex.cases)
    fp["cases"].push_back(
        {{"name", cs.name}, {"digest", cs.error.empty() ? digest(instanceToYaml(cs.instance)) : "-"}});
  for (const PlannerConfig &pc : ex.planners)
    fp["planners"].push_back({{"label", pc.label}, {"planner", pc.planner}, {"options", pc.options}});
  ex.fingerprint = fp.dump();

  int units = 0;
  std::map<std::string, int> chains;
  for (size_t ci = 0; ci < ex.cases.size(); ++ci) {
    const Case &cs = ex.cases[ci];
    if (!cs.error.empty())
      continue;
    for (size_t pi = 0; pi < ex.planners.size(); ++pi)
      for (size_t si = 0; si < ex.seeds.size(); ++si) {
        const unsigned seed = ex.seeds[si];
        Trial t;
        t.caseIndex = static_cast<int>(ci);
        t.plannerIndex = static_cast<int>(pi);
        t.seed = seed;
        t.seedIndex = static_cast<int>(si);
        const std::string chain = (cs.generated ? "g:" + cs.group : "c:" + cs.name) + "#" + std::to_string(pi);
        t.chain = chains.emplace(chain, static_cast<int>(chains.size())).first->second;
        t.key = cs.name + "." + ex.planners[pi].label + ".s" + std::to_string(seed);
        t.index = static_cast<int>(ex.trials.size());
        t.unit = units++;
        ex.trials.push_back(t);
        if (!ex.freeFlow || cs.robots < 2)
          continue;
        for (int r = 0; r < cs.robots; ++r) {
          Trial f = t;
          f.kind = TrialKind::FreeFlow;
          f.robot = r;
          f.key = t.key + ".r" + std::to_string(r);
          f.index = static_cast<int>(ex.trials.size());
          ex.trials.push_back(f);
        }
      }
  }
  return ex;
}

Experiment loadExperiment(const std::string &path, const OptionCheck &checkOption) {
  const std::string text = yaml::readFile(path);
  return parseExperiment(text, path, fs::path(path).parent_path().string(), checkOption);
}

std::pair<int, int> parseShard(const std::string &text) {
  const size_t slash = text.find('/');
  int i = -1, n = 0;
  try {
    if (slash != std::string::npos && slash > 0 && slash + 1 < text.size()) {
      size_t a = 0, b = 0;
      i = std::stoi(text.substr(0, slash), &a);
      n = std::stoi(text.substr(slash + 1), &b);
      if (a != slash || b != text.size() - slash - 1)
        n = 0;
    }
  } catch (const std::exception &) {
    n = 0;
  }
  if (n < 1 || i < 0 || i >= n)
    inputError("--shard", 0, "", "expected I/N with 0 <= I < N (e.g. 0/4), got '" + text + "'");
  return {i, n};
}

} // namespace karc::bench
